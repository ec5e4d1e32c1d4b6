// Small HDF5 (C API) helpers behind common/artifact.cpp: owning handles,
// path walking, string attributes and type inspection. Internal to
// railmodal_common; stage code uses ArtifactWriter / ArtifactReader.
//
// Every function reports failure by returning a negative id / false /
// std::nullopt or by throwing std::runtime_error with the innermost HDF5
// message: the caller knows the file and dataset and words the error.
#pragma once

#include <hdf5.h>

#include <optional>
#include <string>
#include <vector>

namespace railmodal::io::h5 {

// Turns HDF5's automatic error-stack printing off (once per process): errors
// reach the user as one exception message, not as HDF5's stack dump.
void silence_errors();

// The innermost message of HDF5's current error stack ("" if none), e.g.
// "unable to open file: name = 'x.h5', errno = 2".
std::string last_error();

// An owned hid_t, closed with the function matching its kind.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now; returns false if HDF5 reports a failure (e.g. a failed flush).
  bool reset();

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

// Throws std::runtime_error("<what>: <HDF5 message>") when id < 0.
Handle checked(hid_t id, Handle::Closer close, const std::string& what);
// Throws std::runtime_error("<what>: <HDF5 message>") when status < 0.
void check(herr_t status, const std::string& what);

// Does `path` ("a/b/c", relative to `location`) name an existing object?
// Walks the components, so a missing intermediate group is simply false;
// "" and "/" name the root group.
bool exists(hid_t location, const std::string& path);

// Opens an object (group or dataset) or returns an invalid handle.
Handle open_object(hid_t location, const std::string& path);
// H5I_DATASET, H5I_GROUP, ... of an open object.
H5I_type_t kind(hid_t object);

// Link-creation properties that create missing intermediate groups.
Handle intermediate_groups();

// The variable-length UTF-8 string type that h5py reads as str.
Handle string_type();
// The compound {r, i} of float64 that h5py reads as complex128.
Handle complex_type();

// Attributes: written on an open object, replacing a previous value.
void write_string_attribute(hid_t object, const std::string& key, const std::string& value);
void write_double_attribute(hid_t object, const std::string& key, double value);
void write_int64_attribute(hid_t object, const std::string& key, long long value);

enum class AttributeKind { missing, string, integer, real, other };
AttributeKind attribute_kind(hid_t object, const std::string& key);
// Read a scalar (or one-element) attribute of the matching kind; the caller
// checked attribute_kind first. Strings may be variable or fixed length.
std::string read_string_attribute(hid_t object, const std::string& key);
double read_double_attribute(hid_t object, const std::string& key);
long long read_int64_attribute(hid_t object, const std::string& key);

// Element class of a dataset, as the reader distinguishes them.
enum class ElementKind { real, integer, complex, other };
ElementKind element_kind(hid_t dataset);
const char* describe(ElementKind kind);

// Dimensions of a dataset's dataspace (empty for a scalar dataspace).
std::vector<hsize_t> dimensions(hid_t dataset);

}  // namespace railmodal::io::h5
