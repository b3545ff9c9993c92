#include "core/atomic_file.hpp"

#include "core/error.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <random>
#include <system_error>

namespace deconflict {

namespace {

// The CLI prints an InputError as one line, so a path may not break it.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

InputError cannot_write(const std::string& path, const std::string& reason) {
  return InputError(one_line(path + ": cannot write: " + reason));
}

// Where writing `path` really goes (see AtomicFile).
std::string write_target(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path target(path);
  for (int hops = 0; fs::is_symlink(fs::symlink_status(target, ec)); ++hops) {
    if (hops == 40) throw cannot_write(path, "too many levels of symbolic links");
    const fs::path link = fs::read_symlink(target, ec);
    if (ec) throw cannot_write(path, ec.message());
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
  const fs::file_status status = fs::status(target, ec);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw cannot_write(path, "not a regular file (give a file path, or - for standard output where the command "
                             "allows it)");
  return target.string();
}

std::string random_suffix(std::random_device& random) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  std::uniform_int_distribution<std::size_t> pick(0, sizeof(kAlphabet) - 2);
  std::string suffix(6, 'X');
  for (char& c : suffix) c = kAlphabet[pick(random)];
  return suffix;
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : requested_(path), target_(write_target(path)) {
  // O_EXCL with a random name rather than mkstemp: mkstemp creates the file
  // 0600, and the renamed result should get the usual 0666 & ~umask.
  std::random_device random;
  for (int attempt = 0; fd_ < 0; ++attempt) {
    temporary_ = target_ + ".tmp." + random_suffix(random);
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && (errno != EEXIST || attempt == 100)) {
      temporary_.clear();
      throw cannot_write(requested_, std::generic_category().message(errno));
    }
  }
}

AtomicFile::~AtomicFile() {
  if (temporary_.empty()) return;
  if (fd_ >= 0) ::close(fd_);
  ::unlink(temporary_.c_str());
}

void AtomicFile::fail(int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temporary_.c_str());
  temporary_.clear();
  throw cannot_write(requested_, std::generic_category().message(err));
}

void AtomicFile::write(std::string_view text) {
  if (temporary_.empty()) throw cannot_write(requested_, "already committed");
  while (!text.empty()) {
    const ssize_t n = ::write(fd_, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(n < 0 ? errno : EIO);
    text.remove_prefix(static_cast<std::size_t>(n));
  }
}

void AtomicFile::commit() {
  if (temporary_.empty()) throw cannot_write(requested_, "already committed");
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) fail(errno);
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) fail(errno);
  temporary_.clear();
}

void write_file_atomically(const std::string& path, std::string_view content) {
  AtomicFile file(path);
  file.write(content);
  file.commit();
}

}  // namespace deconflict
