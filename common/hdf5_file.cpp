#include "hdf5_file.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "write_error.hpp"

namespace fsiv {

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error("HDF5: " + what + " (" + path + ")");
}

/// The system's cause of the error on HDF5's stack: its file drivers record errno in the
/// message ("..., errno = 28, error message = 'No space left on device', ...").
herr_t find_errno(unsigned, const H5E_error2_t* e, void* data) {
  const char* at = e->desc ? std::strstr(e->desc, "errno = ") : nullptr;
  if (at) *static_cast<int*>(data) = std::atoi(at + 8);
  return 0;
}

/// A write that failed: WriteError with the system's cause where HDF5 recorded one.
[[noreturn]] void fail_write(const std::string& what, const std::string& path) {
  int err = 0;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_errno, &err);
  const std::string file = path.substr(0, path.find(':'));
  throw WriteError(file, "HDF5: " + what + " (" + path + ")" + (err ? ": " + errno_text(err) : ""));
}

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

}  // namespace

Hdf5Group::~Hdf5Group() {
  if (id_ >= 0 && H5Iget_type(id_) == H5I_GROUP) H5Gclose(id_);
}

Hdf5Group& Hdf5Group::operator=(Hdf5Group&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && H5Iget_type(id_) == H5I_GROUP) H5Gclose(id_);
    id_ = o.id_;
    path_ = std::move(o.path_);
    o.id_ = -1;
  }
  return *this;
}

bool Hdf5Group::has(const std::string& name) const {
  return H5Lexists(id_, name.c_str(), H5P_DEFAULT) > 0;
}

Hdf5Group Hdf5Group::create_group(const std::string& name) {
  hid_t g = H5Gcreate2(id_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) fail_write("cannot create group", path_ + "/" + name);
  return Hdf5Group(g, path_ + "/" + name);
}

Hdf5Group Hdf5Group::open_group(const std::string& name) const {
  if (!has(name)) fail("no such group", path_ + "/" + name);
  hid_t g = H5Gopen2(id_, name.c_str(), H5P_DEFAULT);
  if (g < 0) fail("cannot open group", path_ + "/" + name);
  return Hdf5Group(g, path_ + "/" + name);
}

std::vector<std::string> Hdf5Group::children() const {
  std::vector<std::string> names;
  H5Literate(id_, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
  return names;
}

std::vector<hsize_t> Hdf5Group::dims(const std::string& name) const {
  H5O_info_t info;
#if H5_VERSION_GE(1, 12, 0)
  if (H5Oget_info_by_name3(id_, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) fail("no object " + name, path_);
#else
  if (H5Oget_info_by_name2(id_, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) fail("no object " + name, path_);
#endif
  if (info.type != H5O_TYPE_DATASET) return {};
  Handle set{H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose};
  Handle space{H5Dget_space(set.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> out(static_cast<size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.id, out.data(), nullptr);
  return out;
}

template <class T>
static void write_array(hid_t parent, const std::string& path, const std::string& name,
                        const std::vector<T>& data, std::vector<hsize_t> dims, hid_t type) {
  if (dims.empty()) dims = {static_cast<hsize_t>(data.size())};
  Handle space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose};
  if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(parent, name.c_str(), H5P_DEFAULT);
  Handle set{H5Dcreate2(parent, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose};
  if (set.id < 0) fail_write("cannot create dataset", path + "/" + name);
  if (!data.empty() && H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail_write("cannot write dataset", path + "/" + name);
}

void Hdf5Group::write(const std::string& name, const std::vector<double>& data, std::vector<hsize_t> dims) {
  write_array(id_, path_, name, data, std::move(dims), H5T_NATIVE_DOUBLE);
}

void Hdf5Group::write(const std::string& name, const std::vector<int>& data, std::vector<hsize_t> dims) {
  write_array(id_, path_, name, data, std::move(dims), H5T_NATIVE_INT);
}

void Hdf5Group::append(const std::string& name, const std::vector<double>& values) {
  const std::string where = path_ + "/" + name;
  hsize_t old_size = 0;
  Handle set{-1, H5Dclose};
  if (has(name)) {
    set.id = H5Dopen2(id_, name.c_str(), H5P_DEFAULT);
    Handle space{H5Dget_space(set.id), H5Sclose};
    if (set.id < 0 || H5Sget_simple_extent_ndims(space.id) != 1) fail("not a series dataset", where);
    H5Sget_simple_extent_dims(space.id, &old_size, nullptr);
  } else {
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 1024;
    Handle space{H5Screate_simple(1, &zero, &unlimited), H5Sclose};
    Handle plist{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
    H5Pset_chunk(plist.id, 1, &chunk);
    set.id = H5Dcreate2(id_, name.c_str(), H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT, plist.id, H5P_DEFAULT);
    if (set.id < 0) fail_write("cannot create dataset", where);
  }
  if (values.empty()) return;
  const hsize_t n = values.size(), new_size = old_size + n;
  if (H5Dset_extent(set.id, &new_size) < 0) fail_write("cannot extend dataset", where);
  Handle file_space{H5Dget_space(set.id), H5Sclose};
  Handle mem_space{H5Screate_simple(1, &n, nullptr), H5Sclose};
  H5Sselect_hyperslab(file_space.id, H5S_SELECT_SET, &old_size, nullptr, &n, nullptr);
  if (H5Dwrite(set.id, H5T_NATIVE_DOUBLE, mem_space.id, file_space.id, H5P_DEFAULT, values.data()) < 0)
    fail_write("cannot write dataset", where);
}

std::vector<double> Hdf5Group::read(const std::string& name, std::vector<hsize_t>* dims) const {
  if (!has(name)) fail("no such dataset", path_ + "/" + name);
  Handle set{H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail("cannot open dataset", path_ + "/" + name);
  Handle space{H5Dget_space(set.id), H5Sclose};
  int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> d(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space.id, d.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t k : d) n *= k;
  std::vector<double> out(n);
  if (n > 0 && H5Dread(set.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail("cannot read dataset", path_ + "/" + name);
  if (dims) *dims = d;
  return out;
}

void Hdf5Group::write_text(const std::string& name, const std::string& text) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, text.empty() ? 1 : text.size());
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle set{H5Dcreate2(id_, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  if (set.id < 0 || H5Dwrite(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.empty() ? "" : text.data()) < 0)
    fail_write("cannot write text dataset " + name, path_);
}

std::string Hdf5Group::read_text(const std::string& name) const {
  if (!has(name)) fail("no such dataset", path_ + "/" + name);
  Handle set{H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose};
  Handle type{H5Dget_type(set.id), H5Tclose};
  if (set.id < 0 || H5Tget_class(type.id) != H5T_STRING) fail("not a text dataset", path_ + "/" + name);
  std::string out(H5Tget_size(type.id), '\0');
  if (H5Dread(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) fail("cannot read dataset", path_ + "/" + name);
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

void Hdf5Group::set_attribute(const std::string& name, const std::string& value) {
  set_dataset_attribute(".", name, value);
}

void Hdf5Group::set_attribute(const std::string& name, double value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists(id_, name.c_str()) > 0) H5Adelete(id_, name.c_str());
  Handle attr{H5Acreate2(id_, name.c_str(), H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (attr.id < 0 || H5Awrite(attr.id, H5T_NATIVE_DOUBLE, &value) < 0)
    fail_write("cannot write attribute " + name, path_);
}

void Hdf5Group::set_dataset_attribute(const std::string& dataset, const std::string& name, const std::string& value) {
  // dataset "." is this group itself (set_attribute)
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, value.empty() ? 1 : value.size());
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists_by_name(id_, dataset.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(id_, dataset.c_str(), name.c_str(), H5P_DEFAULT);
  Handle attr{H5Acreate_by_name(id_, dataset.c_str(), name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT),
              H5Aclose};
  if (attr.id < 0 || H5Awrite(attr.id, type.id, value.empty() ? "" : value.data()) < 0)
    fail_write("cannot write attribute " + name + (dataset == "." ? "" : " of " + dataset), path_);
}

bool Hdf5Group::has_attribute(const std::string& name) const { return H5Aexists(id_, name.c_str()) > 0; }

std::string Hdf5Group::string_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("no attribute " + name, path_);
  Handle attr{H5Aopen(id_, name.c_str(), H5P_DEFAULT), H5Aclose};
  Handle type{H5Aget_type(attr.id), H5Tclose};
  size_t n = H5Tget_size(type.id);
  std::string out(n, '\0');
  Handle mem{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(mem.id, n);
  if (H5Aread(attr.id, mem.id, out.data()) < 0) fail("cannot read attribute " + name, path_);
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

double Hdf5Group::double_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("no attribute " + name, path_);
  Handle attr{H5Aopen(id_, name.c_str(), H5P_DEFAULT), H5Aclose};
  double v = 0;
  if (H5Aread(attr.id, H5T_NATIVE_DOUBLE, &v) < 0) fail("cannot read attribute " + name, path_);
  return v;
}

Hdf5File::Hdf5File(const std::string& filename, Mode mode) : root_(-1, filename + ":") {
  // No library clean-up at exit: a file abandoned after a failed write must not be
  // flushed then (its half-written metadata would spoil what is on disk), and HDF5's
  // clean-up of such a file crashed. Every file here is closed explicitly.
  static const bool no_atexit = (H5dont_atexit(), true);
  (void)no_atexit;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by exceptions
  file_ = mode == Mode::create ? H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)
                               : H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) {
    if (mode == Mode::create) fail_write("cannot create file", filename);
    fail("cannot open file", filename);
  }
  hid_t root = H5Gopen2(file_, "/", H5P_DEFAULT);
  root_ = Hdf5Group(root, filename + ":");
}

Hdf5File::~Hdf5File() {
  if (file_ < 0) return;
  root_ = Hdf5Group(-1, "");
  H5Fclose(file_);
}

void Hdf5File::flush() {
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) fail_write("cannot flush the file", root_.path());
}

void Hdf5File::close() {
  if (file_ < 0) return;
  const std::string path = root_.path();
  root_ = Hdf5Group(-1, "");
  const hid_t f = file_;
  file_ = -1;
  if (H5Fclose(f) < 0) fail_write("cannot close the file", path);
}

void Hdf5File::abandon() {
  file_ = -1;  // the root group's id closes with root_; the file's stays open, unflushed
}

}  // namespace fsiv
