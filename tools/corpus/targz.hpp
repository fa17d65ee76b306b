#pragma once
// Reading the regular files of a gzip-compressed tar archive in memory (the Breakfast and 50 Salads
// groundTruth packages), with zlib: no temporary directory and no external `tar`. ustar, GNU long names
// (`L`) and pax headers (`x`, whose `path` is honoured) are understood; other entry types are skipped.
#include <string>
#include <vector>

namespace taskrec::corpus {

struct ArchiveFile {
  std::string name;     // the path inside the archive
  std::string content;
};

// Throws CorpusError naming the archive on a read error or a malformed header.
std::vector<ArchiveFile> read_tar_gz(const std::string& path);

}  // namespace taskrec::corpus
