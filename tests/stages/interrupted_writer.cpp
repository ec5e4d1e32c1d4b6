// railmodal-test-interrupted-writer: a stage tool that opens its artifact, writes one dataset and then waits
// to be signalled: the subject of the interruption tests (a real tool's temporary file lives only for the
// instant of its write, too short to signal it reliably).
#include <unistd.h>

#include <Eigen/Dense>
#include <string>

#include "common/log.hpp"
#include "common/stage_tool.hpp"

int main(int argc, char** argv) {
  railmodal::StageTool tool("test-interrupted-writer", "Opens its artifact and waits for a signal.");
  std::string out_path;
  tool.app().add_option("-o,--out", out_path, "artifact to (not) write")->required();
  return tool.run(argc, argv, [&] {
    auto out = tool.create_artifact(out_path, "railmodal.test", 1, {});
    out.write("x", Eigen::VectorXd::LinSpaced(1000, 0.0, 1.0), "1");
    railmodal::log::warn("writing ", out_path);
    for (;;) pause();
  });
}
