// A file that is written whole or not at all: the text goes into a
// temporary file beside the target, which replaces the target by a rename
// once it is complete, so a reader (or a process killed mid-write) never
// sees a part. Every file the project writes goes through it.
#pragma once

#include <string>
#include <string_view>

namespace deconflict {

// The target is `path`, or what it links to: a symbolic link is written
// through to its target (the link stays a link); a path that exists and is
// not a regular file (a FIFO, a device, a folder) is refused rather than
// replaced. Each failure is InputError("PATH: cannot write: REASON"), and no
// failure leaves the temporary file behind.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);  // creates the temporary file
  ~AtomicFile();                                 // not committed: the temporary is removed, the target untouched
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view text);
  // Closes the temporary and renames it over the target.
  void commit();

 private:
  [[noreturn]] void fail(int err);
  std::string requested_;  // the path as given, for messages
  std::string target_;
  std::string temporary_;
  int fd_ = -1;
};

// The whole of `content` as the file `path`, through an AtomicFile.
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace deconflict
