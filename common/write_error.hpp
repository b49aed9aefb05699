#pragma once
/// \file write_error.hpp
/// A failed write of an output (a run file, its XDMF sidecar, a log, a JSON or CSV
/// table): the file and the system's cause (no space left on device, permission denied,
/// disk quota exceeded, file too large). Commands exit with their own code for it
/// (cli.hpp: 4), never with "bad input" and never by a signal; a run keeps what it wrote
/// before (run_writer.hpp).
#include <stdexcept>
#include <string>

namespace fsiv {

class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& file, const std::string& cause)
      : std::runtime_error("cannot write " + file + ": " + cause), file_(file), cause_(cause) {}
  const std::string& file() const { return file_; }
  const std::string& cause() const { return cause_; }

 private:
  std::string file_, cause_;
};

/// The system's text for an errno value, lower case ("no space left on device").
std::string errno_text(int err);

/// Writes `text` to `path` whole or not at all: into PATH.partial, closed, then renamed.
/// Throws WriteError naming the cause; no .partial is left behind.
void write_file(const std::string& path, const std::string& text);

/// Reserves `bytes` of disk space past the end of `path` without changing its size
/// (fallocate with FALLOC_FL_KEEP_SIZE, which counts against a quota), so that the
/// writes that follow cannot run out of space part-way. Throws WriteError naming the
/// cause if the space is not there or the file would pass the file-size limit (ulimit
/// -f); where the file system cannot reserve, the free space is checked instead.
void reserve_space(const std::string& path, long long bytes);
/// Frees what a reservation left past the end of `path` (a truncation to its size).
void release_reserve(const std::string& path);

}  // namespace fsiv
