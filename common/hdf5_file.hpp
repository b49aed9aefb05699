#pragma once
/// \file hdf5_file.hpp
/// A small RAII layer over the HDF5 C API (measured here: the C++ API adds odd
/// definitions). Groups own their hid_t; errors become std::runtime_error naming the
/// file and object, and a failed write WriteError with the system's cause
/// (write_error.hpp). Datasets are double arrays in row-major order.
#include <hdf5.h>

#include <string>
#include <vector>

namespace fsiv {

class Hdf5Group {
 public:
  Hdf5Group(hid_t id, std::string path) : id_(id), path_(std::move(path)) {}
  Hdf5Group(const Hdf5Group&) = delete;
  Hdf5Group& operator=(const Hdf5Group&) = delete;
  Hdf5Group(Hdf5Group&& o) noexcept : id_(o.id_), path_(std::move(o.path_)) { o.id_ = -1; }
  Hdf5Group& operator=(Hdf5Group&& o) noexcept;
  ~Hdf5Group();

  hid_t id() const { return id_; }
  const std::string& path() const { return path_; }
  bool has(const std::string& name) const;

  Hdf5Group create_group(const std::string& name);
  Hdf5Group open_group(const std::string& name) const;
  std::vector<std::string> children() const;
  /// The dimensions of dataset `name` (empty for a group or a scalar).
  std::vector<hsize_t> dims(const std::string& name) const;

  void write(const std::string& name, const std::vector<double>& data, std::vector<hsize_t> dims = {});
  void write(const std::string& name, const std::vector<int>& data, std::vector<hsize_t> dims = {});
  /// Appends to the 1-D dataset `name`, created (chunked, extendible) if absent: a series
  /// that grows in the file as the run goes.
  void append(const std::string& name, const std::vector<double>& values);
  std::vector<double> read(const std::string& name, std::vector<hsize_t>* dims = nullptr) const;
  /// A text as a scalar string dataset: unlike an attribute (64 KB at most in an object
  /// header), a dataset holds a text of any length.
  void write_text(const std::string& name, const std::string& text);
  std::string read_text(const std::string& name) const;

  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, double value);
  /// A text attribute of this group's dataset `dataset` (a series' unit, say; "." is the group itself).
  void set_dataset_attribute(const std::string& dataset, const std::string& name, const std::string& value);
  std::string string_attribute(const std::string& name) const;
  double double_attribute(const std::string& name) const;
  bool has_attribute(const std::string& name) const;

 private:
  hid_t id_;
  std::string path_;
};

class Hdf5File {
 public:
  enum class Mode { create, read };
  Hdf5File(const std::string& filename, Mode mode);
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;
  ~Hdf5File();
  Hdf5Group& root() { return root_; }
  const Hdf5Group& root() const { return root_; }
  /// Writes everything to disk: what is there afterwards is a file that opens.
  void flush();
  /// Closes the file, throwing WriteError if its last writes fail (the destructor closes
  /// silently).
  void close();
  /// After a failed write: never touch the file again (no flush, no close), so that it
  /// stays as the last flush left it. Its handle is left open until the process exits.
  void abandon();

 private:
  hid_t file_ = -1;
  Hdf5Group root_;
};

}  // namespace fsiv
