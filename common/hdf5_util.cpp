#include "common/hdf5_util.hpp"

#include <cstring>
#include <mutex>
#include <stdexcept>

namespace railmodal::io::h5 {

void silence_errors() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

std::string last_error() {
  std::string message;
  // Walking upward visits the innermost (most specific) error first.
  auto innermost = [](unsigned n, const H5E_error2_t* error, void* data) -> herr_t {
    if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(data) = error->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &message);
  return message;
}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    close_ = other.close_;
    other.id_ = -1;
  }
  return *this;
}

bool Handle::reset() {
  bool ok = true;
  if (id_ >= 0 && close_ != nullptr) ok = close_(id_) >= 0;
  id_ = -1;
  return ok;
}

Handle checked(hid_t id, Handle::Closer close, const std::string& what) {
  if (id < 0) throw std::runtime_error(what + ": " + last_error());
  return Handle(id, close);
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what + ": " + last_error());
}

bool exists(hid_t location, const std::string& path) {
  std::string prefix;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    if (end > start) {
      if (!prefix.empty()) prefix += '/';
      prefix.append(path, start, end - start);
      if (H5Lexists(location, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (H5Oexists_by_name(location, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    start = end + 1;
  }
  return true;  // every component exists (none: the root group)
}

Handle open_object(hid_t location, const std::string& path) {
  if (!exists(location, path)) return {};
  return Handle(H5Oopen(location, path.c_str(), H5P_DEFAULT), H5Oclose);
}

H5I_type_t kind(hid_t object) {
  return H5Iget_type(object);
}

Handle intermediate_groups() {
  Handle properties = checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "link properties");
  check(H5Pset_create_intermediate_group(properties.get(), 1), "link properties");
  return properties;
}

Handle string_type() {
  Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), H5T_VARIABLE), "string type");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "string type");
  return type;
}

Handle complex_type() {
  Handle type = checked(H5Tcreate(H5T_COMPOUND, 2 * sizeof(double)), H5Tclose, "complex type");
  check(H5Tinsert(type.get(), "r", 0, H5T_NATIVE_DOUBLE), "complex type");
  check(H5Tinsert(type.get(), "i", sizeof(double), H5T_NATIVE_DOUBLE), "complex type");
  return type;
}

namespace {

Handle create_attribute(hid_t object, const std::string& key, hid_t type) {
  const std::string what = "attribute '" + key + "'";
  if (H5Aexists(object, key.c_str()) > 0) check(H5Adelete(object, key.c_str()), what);
  Handle scalar = checked(H5Screate(H5S_SCALAR), H5Sclose, what);
  return checked(H5Acreate2(object, key.c_str(), type, scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                 what);
}

Handle open_attribute(hid_t object, const std::string& key) {
  return checked(H5Aopen(object, key.c_str(), H5P_DEFAULT), H5Aclose, "attribute '" + key + "'");
}

}  // namespace

void write_string_attribute(hid_t object, const std::string& key, const std::string& value) {
  Handle type = string_type();
  Handle attribute = create_attribute(object, key, type.get());
  const char* text = value.c_str();
  check(H5Awrite(attribute.get(), type.get(), &text), "attribute '" + key + "'");
}

void write_double_attribute(hid_t object, const std::string& key, double value) {
  Handle attribute = create_attribute(object, key, H5T_IEEE_F64LE);
  check(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value), "attribute '" + key + "'");
}

void write_int64_attribute(hid_t object, const std::string& key, long long value) {
  Handle attribute = create_attribute(object, key, H5T_STD_I64LE);
  check(H5Awrite(attribute.get(), H5T_NATIVE_LLONG, &value), "attribute '" + key + "'");
}

AttributeKind attribute_kind(hid_t object, const std::string& key) {
  if (H5Aexists(object, key.c_str()) <= 0) return AttributeKind::missing;
  Handle attribute = open_attribute(object, key);
  Handle space = checked(H5Aget_space(attribute.get()), H5Sclose, "attribute '" + key + "'");
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return AttributeKind::other;
  Handle type = checked(H5Aget_type(attribute.get()), H5Tclose, "attribute '" + key + "'");
  switch (H5Tget_class(type.get())) {
    case H5T_STRING:
      return AttributeKind::string;
    case H5T_INTEGER:
      return AttributeKind::integer;
    case H5T_FLOAT:
      return AttributeKind::real;
    default:
      return AttributeKind::other;
  }
}

std::string read_string_attribute(hid_t object, const std::string& key) {
  const std::string what = "attribute '" + key + "'";
  Handle attribute = open_attribute(object, key);
  Handle file_type = checked(H5Aget_type(attribute.get()), H5Tclose, what);
  Handle memory_type = checked(H5Tget_native_type(file_type.get(), H5T_DIR_DEFAULT), H5Tclose, what);
  if (H5Tis_variable_str(memory_type.get()) > 0) {
    char* text = nullptr;
    check(H5Aread(attribute.get(), memory_type.get(), &text), what);
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  // Fixed length (e.g. numpy bytes): padded with NULs or spaces.
  std::vector<char> buffer(H5Tget_size(memory_type.get()) + 1, '\0');
  check(H5Aread(attribute.get(), memory_type.get(), buffer.data()), what);
  std::string value(buffer.data());
  if (H5Tget_strpad(memory_type.get()) == H5T_STR_SPACEPAD) value.erase(value.find_last_not_of(' ') + 1);
  return value;
}

double read_double_attribute(hid_t object, const std::string& key) {
  Handle attribute = open_attribute(object, key);
  double value = 0;
  check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), "attribute '" + key + "'");
  return value;
}

long long read_int64_attribute(hid_t object, const std::string& key) {
  Handle attribute = open_attribute(object, key);
  long long value = 0;
  check(H5Aread(attribute.get(), H5T_NATIVE_LLONG, &value), "attribute '" + key + "'");
  return value;
}

namespace {

bool is_complex_compound(hid_t type) {
  if (H5Tget_nmembers(type) != 2) return false;
  bool ok = true;
  const char* expected_names[2] = {"r", "i"};
  for (unsigned member = 0; member < 2; ++member) {
    char* name = H5Tget_member_name(type, member);
    ok = ok && name != nullptr && std::strcmp(name, expected_names[member]) == 0 &&
         H5Tget_member_class(type, member) == H5T_FLOAT;
    H5free_memory(name);
  }
  return ok;
}

}  // namespace

ElementKind element_kind(hid_t dataset) {
  Handle type = checked(H5Dget_type(dataset), H5Tclose, "dataset type");
  switch (H5Tget_class(type.get())) {
    case H5T_FLOAT:
      return ElementKind::real;
    case H5T_INTEGER:
      return ElementKind::integer;
    case H5T_COMPOUND:
      return is_complex_compound(type.get()) ? ElementKind::complex : ElementKind::other;
    default:
      return ElementKind::other;
  }
}

const char* describe(ElementKind kind) {
  switch (kind) {
    case ElementKind::real:
      return "real";
    case ElementKind::integer:
      return "integer";
    case ElementKind::complex:
      return "complex";
    default:
      return "non-numeric";
  }
}

std::vector<hsize_t> dimensions(hid_t dataset) {
  Handle space = checked(H5Dget_space(dataset), H5Sclose, "dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw std::runtime_error("dataspace: " + last_error());
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

}  // namespace railmodal::io::h5
