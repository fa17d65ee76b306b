#include "tools/corpus/corpus.hpp"

#include <fstream>
#include <istream>
#include <map>
#include <ostream>
#include <sstream>

#include "algo/capacity.hpp"
#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"

namespace taskrec::corpus {

std::size_t Corpus::steps() const {
  std::size_t n = 0;
  for (const Sequence& s : sequences) n += s.steps.size();
  return n;
}

std::vector<std::string> Corpus::tasks() const {
  std::vector<std::string> names;
  for (const Sequence& s : sequences) {
    bool seen = false;
    for (const std::string& n : names) seen |= n == s.task;
    if (!seen) names.push_back(s.task);
  }
  return names;
}

bool append_step(Sequence& seq, Step step) {
  if (!seq.steps.empty() && seq.steps.back() == step) return false;
  seq.steps.push_back(std::move(step));
  return true;
}

namespace {

bool label_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.';
}

bool id_char(char c) { return label_char(c) || c == ':' || c == '/' || c == '+'; }

std::string check_chars(const std::string& s, const char* what, bool (*ok)(char), const char* allowed) {
  if (s.empty()) return std::string("empty `").append(what).append("`");
  for (char c : s) {
    if (!ok(c)) {
      std::string shown = c == ' ' ? "space" : c == '\t' ? "tab" : c == '"' ? "quote" : c == '\0' ? "NUL" : hal::excerpt(std::string(1, c));
      return std::string("`").append(what).append("` `").append(hal::excerpt(s)).append("` has the character ").append(shown).append(
          " (allowed: ").append(allowed).append(")");
    }
  }
  return {};
}

}  // namespace

std::string check_label(const std::string& label, const char* what) {
  std::string e = check_chars(label, what, label_char, "letters, digits and _ . -");
  if (!e.empty()) return e;
  if (label.size() > capacity::kMaxNameLength) {
    return std::string("`").append(what).append("` `").append(hal::excerpt(label)).append("` is longer than kMaxNameLength (")
        .append(std::to_string(capacity::kMaxNameLength)).append(" bytes)");
  }
  if (label == "unknown" || label == "nothing") {
    return std::string("`").append(label).append("` is reserved and cannot be a `").append(what).append("` label");
  }
  return {};
}

std::string check_id(const std::string& id, const char* what) {
  return check_chars(id, what, id_char, "letters, digits and _ . - : / +");
}

Corpus read_corpus(std::istream& in, const std::string& name) {
  Corpus c;
  c.source = name;
  auto fail = [&](long line, const std::string& what) -> CorpusError {
    return CorpusError(std::string(name).append(":").append(std::to_string(line)).append(": ").append(what));
  };
  std::string line;
  long number = 0;
  bool header = false;
  std::map<std::string, std::size_t> index;  // sequence id -> position in c.sequences
  std::vector<bool> ended;                    // per sequence: its end marker was read
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!header) {
      if (line != kHeader) throw fail(number, std::string("the header must be `").append(kHeader).append("`, found `").append(hal::excerpt(line)).append("`"));
      header = true;
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      f.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (f.size() != 5) {
      throw fail(number, std::string("a row has 5 fields (").append(kHeader).append("), found ").append(std::to_string(f.size())));
    }
    ++c.rows;
    const std::string &id = f[0], &task = f[1], &group = f[2], &action = f[3], &object = f[4];
    for (const std::string& e : {check_id(id, "sequence"), check_label(task, "task"), check_id(group, "group")}) {
      if (!e.empty()) throw fail(number, e);
    }
    if (task == "none") throw fail(number, "`none` cannot be a task");
    const bool end_marker = action == "none" && object == "none";
    if (!end_marker) {
      if (action == "none") throw fail(number, "action `none` is only allowed with object `none` (the end marker)");
      if (std::string e = check_label(action, "action"); !e.empty()) throw fail(number, e);
      if (std::string e = check_label(object, "object"); !e.empty()) throw fail(number, e);
    }
    auto it = index.find(id);
    if (it == index.end()) {
      it = index.emplace(id, c.sequences.size()).first;
      Sequence s;
      s.id = id;
      s.task = task;
      s.group = group;
      s.line = static_cast<int>(number);
      c.sequences.push_back(std::move(s));
      ended.push_back(false);
    } else if (it->second + 1 != c.sequences.size()) {
      throw fail(number, std::string("sequence `").append(hal::excerpt(id)).append("` (first row at line ")
                             .append(std::to_string(c.sequences[it->second].line))
                             .append(") continues after other sequences; the rows of a sequence must be contiguous"));
    }
    Sequence& s = c.sequences[it->second];
    if (s.task != task) throw fail(number, std::string("sequence `").append(hal::excerpt(id)).append("` has task `").append(hal::excerpt(s.task)).append("` on its first row and `").append(hal::excerpt(task)).append("` here"));
    if (s.group != group) throw fail(number, std::string("sequence `").append(hal::excerpt(id)).append("` has group `").append(hal::excerpt(s.group)).append("` on its first row and `").append(hal::excerpt(group)).append("` here"));
    if (ended[it->second]) throw fail(number, std::string("sequence `").append(hal::excerpt(id)).append("` continues after its end marker (none,none)"));
    if (end_marker) {
      ended[it->second] = true;
      continue;
    }
    if (!append_step(s, Step{action, object})) ++c.merged;
  }
  if (!header) throw fail(number + 1, std::string("empty file: the header `").append(kHeader).append("` is missing"));
  return c;
}

Corpus read_corpus_file(const std::string& path) {
  std::string text, error;
  if (hal::read_whole_file(path, hal::kMaxTextFileBytes, text, error) != hal::HalStatus::kOk) throw CorpusError(error);
  std::istringstream in(text);
  return read_corpus(in, path);
}

void write_corpus(std::ostream& out, const Corpus& c) {
  out << kHeader << '\n';
  for (const Sequence& s : c.sequences) {
    for (const std::string& e : {check_id(s.id, "sequence"), check_label(s.task, "task"), check_id(s.group, "group")}) {
      if (!e.empty()) throw CorpusError(std::string("writing sequence `").append(s.id).append("`: ").append(e));
    }
    if (s.steps.empty()) {
      out << s.id << ',' << s.task << ',' << s.group << ",none,none\n";
      continue;
    }
    for (const Step& st : s.steps) {
      for (const std::string& e : {check_label(st.action, "action"), check_label(st.object, "object")}) {
        if (!e.empty()) throw CorpusError(std::string("writing sequence `").append(s.id).append("`: ").append(e));
      }
      if (st.action == "none") throw CorpusError(std::string("writing sequence `").append(s.id).append("`: a step with action `none`"));
      out << s.id << ',' << s.task << ',' << s.group << ',' << st.action << ',' << st.object << '\n';
    }
  }
}

void write_corpus_file(const std::string& path, const Corpus& c) {
  std::ostringstream os;
  write_corpus(os, c);
  std::ofstream out(path);
  if (!out) throw OutputError(path + ": cannot open for writing");
  out << os.str();
  out.flush();
  if (!out) throw OutputError(path + ": cannot write");
}

}  // namespace taskrec::corpus
