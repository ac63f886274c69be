#pragma once
// The one HDF5 layer of vasotone (docs/development.md, "HDF5"): move-only handles that close themselves, files
// opened or created through one function, and typed reads and writes of the shapes vasotone stores (1-D and
// 2-D numbers, strings, string and number attributes). Every failure throws one of the project's error types
// (common/errors.h) with a message naming the file and the object path, worded by the file's Report:
// InputError for a malformed input file (a table), IoError for a write that failed (run outputs, tables).
// Used by the tables (common/table/table_io.cpp, common/table/table_checksum.cpp), the run outputs, the reduced transient
// model, the sensitivity results and the tests; no other file includes the HDF5 C header itself.
#include <hdf5.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vasotone::h5 {

// Owns one HDF5 identifier and the function that closes it (H5Fclose, H5Gclose, H5Dclose, H5Sclose, ...).
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  herr_t reset();  // closes now: the close function's status (0 when there was nothing to close)

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// HDF5 prints its error stack on every failed call by default; while one of these lives it prints nothing
// (failures reach the caller as return codes, which this layer turns into one-line exceptions). Restores the
// previous handler, so scopes nest.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// How the failures of one file are worded and typed: prefix + what + suffix, where `what` names the object
// ("dataset /points/fit unreadable (truncated file?)"); InputError (kind input) or IoError (kind io).
struct Report {
  enum class Kind { input, io };
  Kind kind = Kind::input;
  std::string prefix, suffix;
  [[noreturn]] void fail(const std::string& what) const;
};

enum class Charset { ascii, utf8 };  // of a string type
// How a dataset is created. timestamps = false: equal data give equal files. compress: chunks of one row
// (1-D: the whole vector), shuffle and deflate level 6. extendible (1-D only): chunks of 256 elements and no
// maximum size, so Dataset::append adds to it (checkpoints that grow step by step).
struct Layout {
  bool timestamps = true;
  bool compress = false;
  bool extendible = false;
};

// The numeric element types: native (memory) and little-endian file type. double, int32, int64, uint8.
template <class T>
struct Type;
template <>
struct Type<double> {
  static hid_t native() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
};
template <>
struct Type<std::int32_t> {
  static hid_t native() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
};
template <>
struct Type<std::int64_t> {
  static hid_t native() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
};
template <>
struct Type<std::uint8_t> {
  static hid_t native() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
};

// A group, a dataset or a file's root group: its identifier, its path (messages) and its attributes.
class Object {
 public:
  hid_t id() const { return h_.get(); }
  const std::string& path() const { return path_; }  // "/slow/aorta"; "/" for the root
  const Report& report() const { return *report_; }
  [[noreturn]] void fail(const std::string& what) const { report_->fail(what); }
  std::string attribute_path(const std::string& name) const;  // "/slow/aorta/tau_b_Pa", "/complete"

  bool has_attribute(const std::string& name) const;
  void remove_attribute(const std::string& name) const;
  // A fixed-length string of max(1, size) bytes, NUL-padded; a scalar double (IEEE 64 LE); a scalar int64.
  void write_attribute(const std::string& name, const std::string& value, Charset cs = Charset::utf8) const;
  void write_attribute(const std::string& name, double value) const;
  void write_attribute(const std::string& name, std::int64_t value) const;
  // Reads fail with "attribute P missing", "... is not a string", "... is not an integer", "... is not a number".
  std::string attribute_string(const std::string& name) const;  // fixed-length strings only
  double attribute_double(const std::string& name) const;
  std::int64_t attribute_int(const std::string& name) const;

 protected:
  Object(Handle h, std::string path, std::shared_ptr<const Report> report)
      : h_(std::move(h)), path_(std::move(path)), report_(std::move(report)) {}
  Handle open_attribute(const std::string& name) const;
  Handle h_;
  std::string path_;
  std::shared_ptr<const Report> report_;
};

class Dataset : public Object {
 public:
  Dataset(Handle h, std::string path, std::shared_ptr<const Report> report)
      : Object(std::move(h), std::move(path), std::move(report)) {}
  std::vector<hsize_t> dims() const;  // empty for a scalar
  std::string shape() const;          // "720 x 4", "scalar"
  hsize_t size() const;               // number of elements
  // The whole dataset as T, row-major (the caller checks dims first): "dataset P unreadable
  // (truncated file?)" if HDF5 cannot read it.
  // A dataset of another kind (an integer or float32 dataset where doubles are expected, a float or wider integer
  // where integers are) is refused: "dataset P has type int32, expected float64".
  template <class T>
  std::vector<T> read() const;
  template <class T>
  void check_type() const;                        // the type rule of read()
  std::vector<std::string> read_strings() const;  // variable-length strings; a scalar gives one
  template <class T>
  void write_element(hsize_t k, T value) const;  // element k in row-major order (tests edit tables with it)
  // Appends to a 1-D dataset created with Layout::extendible ("dataset P: cannot append" otherwise).
  template <class T>
  void append(const std::vector<T>& values) const;
};

class Group : public Object {
 public:
  Group(Handle h, std::string path, std::shared_ptr<const Report> report)
      : Object(std::move(h), std::move(path), std::move(report)) {}
  std::string child_path(const std::string& name) const;  // absolute names are kept
  // Every link on the way is checked (H5Lexists alone fails when a parent group is missing).
  bool exists(const std::string& name) const;
  Group create_group(const std::string& name) const;
  Group open_group(const std::string& name) const;
  Dataset open(const std::string& name) const;  // "dataset P missing", "cannot open dataset P"
  void remove(const std::string& name) const;   // unlinks
  // An external link `name` to `object` in `file` (a path relative to this file's folder is resolved from there).
  void link_external(const std::string& name, const std::string& file, const std::string& object) const;

  // A numeric dataset of shape dims (row-major data, dims' product elements) in the little-endian file type.
  template <class T>
  Dataset write(const std::string& name, const std::vector<T>& data, const std::vector<hsize_t>& dims,
                Layout layout = {}) const;
  // A scalar fixed-length string (max(1, size) bytes).
  Dataset write_text(const std::string& name, const std::string& value, Charset cs, Layout layout = {}) const;
  // Variable-length strings: 1-D, or one scalar string when `scalar` (values.size() == 1).
  Dataset write_strings(const std::string& name, const std::vector<std::string>& values, Charset cs, Layout layout = {},
                        bool scalar = false) const;

 private:
  Dataset create_dataset(const std::string& name, hid_t type, hid_t space, Layout layout,
                         const std::vector<hsize_t>& dims) const;
};

class File : public Group {
 public:
  enum class Mode { read, read_write };
  using Group::open;  // open(dataset name), beside the static open(path, mode, ...)
  // `failure` is the whole message if the file cannot be opened / created (default: the report's wording of
  // "cannot open the file" / "cannot create the file"). An empty report prefix becomes "PATH: ". fapl: a file
  // access property list (in_memory_fapl()).
  static File open(const std::string& path, Mode mode, Report report, const std::string& failure = "",
                   hid_t fapl = H5P_DEFAULT);
  static File create(const std::string& path, Report report, const std::string& failure = "", hid_t fapl = H5P_DEFAULT);
  const std::string& name() const { return name_; }   // the path it was opened with
  void flush(const std::string& failure = "") const;  // `failure` as in open; default "flush failed"
  // Every link below the root, without the leading '/' (H5Lvisit); `failure` as in open.
  std::vector<std::string> link_names(const std::string& failure = "") const;
  void close();  // "closing the file" on failure

 private:
  File(Handle h, std::string name, std::shared_ptr<const Report> report)
      : Group(std::move(h), "/", std::move(report)), name_(std::move(name)) {}
  std::string name_;
};

bool is_hdf5(const std::string& path);  // a valid superblock (H5Fis_hdf5 > 0)

}  // namespace vasotone::h5
