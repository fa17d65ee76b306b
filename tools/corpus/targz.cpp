#include "tools/corpus/targz.hpp"

#include <zlib.h>

#include <cstring>
#include <memory>

#include "tools/corpus/corpus.hpp"

namespace taskrec::corpus {

namespace {

struct GzCloser {
  void operator()(gzFile_s* f) const { gzclose(f); }
};

std::size_t octal(const char* p, std::size_t n) {
  std::size_t v = 0;
  for (std::size_t k = 0; k < n && p[k] != '\0' && p[k] != ' '; ++k) {
    if (p[k] < '0' || p[k] > '7') return static_cast<std::size_t>(-1);
    v = v * 8 + static_cast<std::size_t>(p[k] - '0');
  }
  return v;
}

std::string field(const char* p, std::size_t n) { return std::string(p, strnlen(p, n)); }

}  // namespace

std::vector<ArchiveFile> read_tar_gz(const std::string& path) {
  std::unique_ptr<gzFile_s, GzCloser> gz(gzopen(path.c_str(), "rb"));
  if (!gz) throw CorpusError(path + ": cannot open file");
  auto read = [&](char* buf, std::size_t n) {
    std::size_t got = 0;
    while (got < n) {
      const int r = gzread(gz.get(), buf + got, static_cast<unsigned>(n - got));
      if (r < 0) {
        int code = 0;
        throw CorpusError(std::string(path).append(": ").append(gzerror(gz.get(), &code)));
      }
      if (r == 0) break;
      got += static_cast<std::size_t>(r);
    }
    return got;
  };
  std::vector<ArchiveFile> files;
  std::string long_name;
  char header[512];
  for (;;) {
    const std::size_t got = read(header, 512);
    if (got == 0) break;
    if (got < 512) throw CorpusError(path + ": truncated tar header");
    bool zero = true;
    for (char c : header) zero &= c == '\0';
    if (zero) break;  // end of archive
    const std::size_t size = octal(header + 124, 12);
    if (size == static_cast<std::size_t>(-1)) throw CorpusError(path + ": malformed tar header (size)");
    std::string content(size, '\0');
    if (read(content.data(), size) != size) throw CorpusError(path + ": truncated tar entry");
    char pad[512];
    const std::size_t rest = (512 - size % 512) % 512;
    if (read(pad, rest) != rest) throw CorpusError(path + ": truncated tar entry");
    const char type = header[156];
    if (type == 'L') {
      long_name = field(content.data(), content.size());
      continue;
    }
    if (type == 'x') {
      // pax records "<len> key=value\n"; only `path` matters here.
      std::size_t at = 0;
      while (at < content.size()) {
        const std::size_t space = content.find(' ', at);
        if (space == std::string::npos) break;
        const std::size_t len = std::strtoul(content.c_str() + at, nullptr, 10);
        if (len == 0 || at + len > content.size()) break;
        const std::string record = content.substr(space + 1, at + len - space - 2);
        if (record.rfind("path=", 0) == 0) long_name = record.substr(5);
        at += len;
      }
      continue;
    }
    std::string name = field(header, 100);
    if (std::memcmp(header + 257, "ustar", 5) == 0 && header[345] != '\0') {
      name = field(header + 345, 155) + "/" + name;
    }
    if (!long_name.empty()) {
      name = long_name;
      long_name.clear();
    }
    if (type == '0' || type == '\0') files.push_back({name, std::move(content)});
  }
  return files;
}

}  // namespace taskrec::corpus
