#pragma once
// Reading the regular files of a gzip-compressed tar archive in memory (the Breakfast and 50 Salads
// groundTruth packages), with zlib: no temporary directory and no external `tar`. ustar, GNU long names
// (`L`) and pax headers (`x`, whose `path` is honoured) are understood; other entry types are skipped.
#include <cstddef>
#include <string>
#include <vector>

namespace taskrec::corpus {

struct ArchiveFile {
  std::string name;     // the path inside the archive
  std::string content;
};

// The bound on an archive, compressed and inflated (Breakfast's inflates to about 40 MB).
inline constexpr std::size_t kMaxArchiveBytes = std::size_t{1} << 30;

// Throws CorpusError naming the archive on a read error or a malformed header. The archive must be a
// regular file; every entry's stated size is checked against the bytes that follow before it is copied.
std::vector<ArchiveFile> read_tar_gz(const std::string& path);
// The two steps, on bytes (`name` in messages): a gzip stream inflated up to `max_bytes`, and a tar.
std::string gunzip(const std::string& gz, const std::string& name, std::size_t max_bytes);
std::vector<ArchiveFile> parse_tar(const std::string& tar, const std::string& name);

}  // namespace taskrec::corpus
