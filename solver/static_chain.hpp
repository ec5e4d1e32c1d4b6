// The chain of artifacts behind a static correction: railmodal-static records the SHA-256 of the FE and
// modes artifacts it was computed from (the `inputs` of railmodal.static, docs/artifacts.md); a correction
// used with other modes (another mode set of the same model, or another model) would add the residual
// flexibility of the wrong discarded modes without a word.
#pragma once

#include <filesystem>

namespace railmodal::solver {

// InputError unless `static_file` was computed from the modes artifact `modes_file`, by content (a renamed
// or copied modes file still matches):
//   "rail.static.h5 was computed from modes with SHA-256 ab12… (other.modes.h5), not from rail.modes.h5
//   (cd34…)"
// followed, when the FE input the modes record differs from the static correction's, by both FE inputs.
// The modes file is hashed once per process (io::sha256_of_file memoises), so recording it among the
// output's inputs afterwards costs nothing more.
void require_static_of_modes(const std::filesystem::path& static_file,
                             const std::filesystem::path& modes_file);

}  // namespace railmodal::solver
