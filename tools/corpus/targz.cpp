#include "tools/corpus/targz.hpp"

#include <zlib.h>

#include <cstring>

#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
#include "tools/corpus/corpus.hpp"

namespace taskrec::corpus {

namespace {

std::size_t octal(const char* p, std::size_t n) {
  std::size_t v = 0;
  for (std::size_t k = 0; k < n && p[k] != '\0' && p[k] != ' '; ++k) {
    if (p[k] < '0' || p[k] > '7' || v > (~std::size_t{0} >> 4)) return static_cast<std::size_t>(-1);
    v = v * 8 + static_cast<std::size_t>(p[k] - '0');
  }
  return v;
}

std::string field(const char* p, std::size_t n) { return std::string(p, strnlen(p, n)); }

}  // namespace

std::string gunzip(const std::string& gz, const std::string& name, std::size_t max_bytes) {
  z_stream z{};
  // 16 + MAX_WBITS: a gzip stream (header and CRC), not raw zlib.
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw CorpusError(name + ": zlib cannot start");
  std::string out;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(gz.data()));
  z.avail_in = static_cast<uInt>(gz.size());
  int r = Z_OK;
  char chunk[1 << 16];
  while (r != Z_STREAM_END) {
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof chunk;
    r = inflate(&z, Z_NO_FLUSH);
    if (r != Z_OK && r != Z_STREAM_END) {
      const std::string what = r == Z_BUF_ERROR ? "truncated gzip data" : z.msg ? z.msg : "corrupt gzip data";
      inflateEnd(&z);
      throw CorpusError(name + ": " + what);
    }
    const std::size_t got = sizeof chunk - z.avail_out;
    if (out.size() + got > max_bytes) {
      inflateEnd(&z);
      throw CorpusError(name + ": inflates to more than " + std::to_string(max_bytes) + " bytes");
    }
    out.append(chunk, got);
  }
  inflateEnd(&z);
  return out;
}

std::vector<ArchiveFile> parse_tar(const std::string& tar, const std::string& path) {
  std::vector<ArchiveFile> files;
  std::string long_name;
  std::size_t at = 0;
  for (;;) {
    if (at == tar.size()) break;
    if (tar.size() - at < 512) throw CorpusError(path + ": truncated tar header");
    const char* header = tar.data() + at;
    at += 512;
    bool zero = true;
    for (std::size_t k = 0; k < 512; ++k) zero &= header[k] == '\0';
    if (zero) break;  // end of archive
    const std::size_t size = octal(header + 124, 12);
    if (size == static_cast<std::size_t>(-1)) throw CorpusError(path + ": malformed tar header (size)");
    // The header's size against the bytes that really follow, before anything is copied.
    if (size > tar.size() - at)
      throw CorpusError(path + ": truncated tar entry `" + hal::excerpt(field(header, 100)) + "`: its header says " +
                        std::to_string(size) + " bytes, " + std::to_string(tar.size() - at) + " follow");
    std::string content = tar.substr(at, size);
    const std::size_t padded = size + (512 - size % 512) % 512;
    at = padded > tar.size() - at ? tar.size() : at + padded;
    const char type = header[156];
    if (type == 'L') {
      long_name = field(content.data(), content.size());
      continue;
    }
    if (type == 'x') {
      // pax records "<len> key=value\n"; only `path` matters here.
      std::size_t p = 0;
      while (p < content.size()) {
        const std::size_t space = content.find(' ', p);
        if (space == std::string::npos) break;
        const std::size_t len = std::strtoul(content.c_str() + p, nullptr, 10);
        if (len == 0 || len > content.size() - p || p + len < space + 2) break;
        const std::string record = content.substr(space + 1, p + len - space - 2);
        if (record.rfind("path=", 0) == 0) long_name = record.substr(5);
        p += len;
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

std::vector<ArchiveFile> read_tar_gz(const std::string& path) {
  std::string gz, error;
  if (hal::read_whole_file(path, kMaxArchiveBytes, gz, error) != hal::HalStatus::kOk) throw CorpusError(error);
  return parse_tar(gunzip(gz, path, kMaxArchiveBytes), path);
}

}  // namespace taskrec::corpus
