#include "tools/corpus/importers.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <tuple>

#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
#include "tools/corpus/targz.hpp"

namespace taskrec::corpus {

namespace fs = std::filesystem;

namespace {

CorpusError error_at(const std::string& file, long line, const std::string& what) {
  return CorpusError(std::string(file).append(":").append(std::to_string(line)).append(": ").append(what));
}

// The whole of a regular annotation file of bounded size.
std::string read_text(const std::string& path) {
  std::string text, error;
  if (hal::read_whole_file(path, hal::kMaxTextFileBytes, text, error) != hal::HalStatus::kOk) throw CorpusError(error);
  return text;
}

std::string base_name(const std::string& name) {
  const std::size_t slash = name.find_last_of('/');
  return slash == std::string::npos ? name : name.substr(slash + 1);
}

std::string strip_txt(const std::string& name) {
  std::string b = base_name(name);
  if (b.size() > 4 && b.compare(b.size() - 4, 4, ".txt") == 0) b.resize(b.size() - 4);
  return b;
}

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = s.find(sep, start);
    out.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

// A frame-label file of the groundTruth folder, with the name messages use for it.
struct FrameFile {
  std::string display;  // "SRC/groundTruth.tar.gz:groundTruth/x.txt" or the file path
  std::string name;     // base name
  std::string content;
};

// groundTruth/ (a directory) or groundTruth.tar.gz under src; only `*.txt` files, sorted by name.
std::vector<FrameFile> load_frame_files(const std::string& src, std::ostream& report) {
  std::vector<FrameFile> files;
  std::size_t other = 0;
  const fs::path dir = fs::path(src) / "groundTruth";
  const fs::path tgz = fs::path(src) / "groundTruth.tar.gz";
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const std::string n = e.path().filename().string();
      if (n.size() <= 4 || n.compare(n.size() - 4, 4, ".txt") != 0) {
        ++other;
        continue;
      }
      files.push_back({e.path().string(), n, read_text(e.path().string())});
    }
  } else if (fs::is_regular_file(tgz)) {
    for (ArchiveFile& f : read_tar_gz(tgz.string())) {
      const std::string n = base_name(f.name);
      if (n.size() <= 4 || n.compare(n.size() - 4, 4, ".txt") != 0) {
        ++other;
        continue;
      }
      files.push_back({tgz.string() + ":" + f.name, n, std::move(f.content)});
    }
  } else {
    throw CorpusError(src + ": neither groundTruth/ nor groundTruth.tar.gz found");
  }
  std::sort(files.begin(), files.end(), [](const FrameFile& a, const FrameFile& b) { return a.name < b.name; });
  if (files.empty()) throw CorpusError(src + ": no groundTruth/*.txt files");
  if (other) report << "  " << other << " files that are not *.txt skipped (not annotation files)\n";
  return files;
}

// mapping.txt (`<id> <label>` lines) when present: the set of allowed labels; empty when absent.
std::set<std::string> load_mapping(const std::string& src) {
  std::set<std::string> labels;
  const fs::path p = fs::path(src) / "mapping.txt";
  if (!fs::exists(p)) return labels;
  std::istringstream in(read_text(p.string()));
  std::string line;
  for (long n = 1; std::getline(in, line); ++n) {
    std::istringstream ls(line);
    std::string id, label, extra;
    ls >> id >> label >> extra;
    if (id.empty() && label.empty()) continue;
    if (label.empty() || !extra.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
      throw error_at(p.string(), n, "a mapping line is `<id> <label>`, found `" + trim(line) + "`");
    }
    labels.insert(label);
  }
  return labels;
}

struct Segment {
  std::string label;
  long frames = 0;
  long line = 0;  // first frame's line
};

std::vector<Segment> run_length(const FrameFile& f, const std::set<std::string>& allowed) {
  std::vector<Segment> segs;
  std::istringstream in(f.content);
  std::string line;
  for (long n = 1; std::getline(in, line); ++n) {
    const std::string label = trim(line);
    if (label.empty()) {
      // A final empty line (file ending in "\n\n") is not a frame; an empty line inside is malformed.
      std::string rest;
      bool more = false;
      while (std::getline(in, rest)) more |= !trim(rest).empty();
      if (more) throw error_at(f.display, n, "empty frame label");
      break;
    }
    if (label.find_first_of(" \t") != std::string::npos) throw error_at(f.display, n, "a frame label is one word, found `" + label + "`");
    if (!allowed.empty() && !allowed.count(label)) throw error_at(f.display, n, "unknown label `" + label + "` (not in mapping.txt)");
    if (segs.empty() || segs.back().label != label) segs.push_back({label, 0, n});
    ++segs.back().frames;
  }
  if (segs.empty()) throw error_at(f.display, 1, "no frames");
  return segs;
}

// Converts frame files to sequences with `to_step` (returns false for a label that is dropped by rule).
struct FrameImport {
  std::size_t frames = 0, segments = 0, dropped_segments = 0, dropped_frames = 0, merged = 0;
};

template <typename ToStep>
Sequence frames_to_sequence(const FrameFile& f, const std::set<std::string>& allowed, ToStep&& to_step,
                            FrameImport& stats) {
  Sequence seq;
  for (const Segment& s : run_length(f, allowed)) {
    stats.frames += static_cast<std::size_t>(s.frames);
    ++stats.segments;
    Step step;
    const int kind = to_step(s.label, step);  // 1 step, 0 dropped by rule, -1 malformed
    if (kind < 0) throw error_at(f.display, s.line, "label `" + s.label + "` cannot be split into (verb, object)");
    if (kind == 0) {
      ++stats.dropped_segments;
      stats.dropped_frames += static_cast<std::size_t>(s.frames);
      continue;
    }
    for (const std::string& e : {check_label(step.action, "action"), check_label(step.object, "object")}) {
      if (!e.empty()) throw error_at(f.display, s.line, e);
    }
    if (!append_step(seq, std::move(step))) ++stats.merged;
  }
  return seq;
}

// Refuses two different raw labels that map to the same (verb, object): they would merge silently.
void check_injective(std::map<std::pair<std::string, std::string>, std::string>& seen, const std::string& label,
                     const Step& step, const std::string& where) {
  auto [it, fresh] = seen.emplace(std::make_pair(step.action, step.object), label);
  if (!fresh && it->second != label) {
    throw CorpusError(where + ": labels `" + it->second + "` and `" + label + "` both map to (" + step.action + ", " +
                      step.object + ")");
  }
}

}  // namespace

std::pair<std::string, std::string> breakfast_label(const std::string& label) {
  // The irregular labels, mapped by hand: the object is the thing handled (what an object classifier
  // sees); the target after `2` / `OnTop` / `Together` is dropped; `take_eggs` uses `egg` like every
  // other egg step. spoon_* and butter_pan split at the `_` like the regular ones (verbs `spoon`, `butter`).
  static const std::map<std::string, std::pair<std::string, std::string>> kIrregular = {
      {"take_eggs", {"take", "egg"}},          {"add_saltnpepper", {"add", "saltnpepper"}},
      {"put_egg2plate", {"put", "egg"}},       {"pour_dough2pan", {"pour", "dough"}},
      {"pour_egg2pan", {"pour", "egg"}},       {"put_pancake2plate", {"put", "pancake"}},
      {"put_fruit2bowl", {"put", "fruit"}},    {"put_toppingOnTop", {"put", "topping"}},
      {"put_bunTogether", {"put", "bun"}},     {"stirfry_egg", {"stirfry", "egg"}},
  };
  if (label == "SIL") return {};
  if (auto it = kIrregular.find(label); it != kIrregular.end()) return it->second;
  const std::size_t u = label.find('_');
  if (u == std::string::npos || u == 0 || u + 1 >= label.size() || label.find('_', u + 1) != std::string::npos) {
    return {};
  }
  return {label.substr(0, u), label.substr(u + 1)};
}

std::pair<std::string, std::string> salads_label(const std::string& label) {
  std::vector<std::string> p = split(label, '_');
  for (const std::string& s : p) {
    if (s.empty()) return {};
  }
  if (p.size() == 2) return {p[0], p[1]};
  if (p.size() == 4 && (p[2] == "into" || p[2] == "onto")) return {p[0], p[1]};
  return {};
}

std::string egtea_label(const std::string& raw) {
  std::string out;
  for (char c : trim(raw)) {
    char l = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    const bool ok = (l >= 'a' && l <= 'z') || (l >= '0' && l <= '9') || l == '.' || l == '-' || l == '_';
    if (!ok) l = '_';
    if (l == '_' && !out.empty() && out.back() == '_') continue;
    out.push_back(l);
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  while (!out.empty() && out.front() == '_') out.erase(out.begin());
  return out;
}

std::string sequence_id_for_source(const std::string& name) {
  const std::string b = strip_txt(trim(name));
  const std::vector<std::string> p = split(b, '_');
  // Breakfast: <person>_<camera>_<person>_<task>: every camera view is the one (person, task) sequence.
  if (p.size() == 4 && p[0] == p[2] && !p[0].empty() && p[0][0] == 'P') return p[0] + "_" + p[3];
  return b;
}

Corpus import_breakfast(const std::string& src, std::ostream& report) {
  report << "import breakfast " << src << "\n";
  const std::set<std::string> allowed = load_mapping(src);
  std::vector<FrameFile> files = load_frame_files(src, report);
  Corpus c;
  c.source = src;
  FrameImport stats;
  std::map<std::string, std::size_t> sessions;  // person_task -> sequence
  std::map<std::pair<std::string, std::string>, std::string> pairs;
  std::size_t views = 0, differing = 0;
  std::vector<std::string> differing_names;
  std::set<std::string> differing_sessions;
  for (const FrameFile& f : files) {
    const std::vector<std::string> p = split(strip_txt(f.name), '_');
    if (p.size() != 4 || p[0] != p[2] || p[0].empty() || p[3].empty()) {
      throw CorpusError(f.display + ": a Breakfast file name is <person>_<camera>_<person>_<task>.txt");
    }
    Sequence seq = frames_to_sequence(
        f, allowed,
        [&](const std::string& label, Step& step) {
          if (label == "SIL") return 0;
          auto [verb, object] = breakfast_label(label);
          if (verb.empty()) return -1;
          step = Step{verb, object};
          check_injective(pairs, label, step, f.display);
          return 1;
        },
        stats);
    ++views;
    seq.id = p[0] + "_" + p[3];
    seq.task = p[3];
    seq.group = p[0];
    auto [it, fresh] = sessions.emplace(seq.id, c.sequences.size());
    if (fresh) {
      c.sequences.push_back(std::move(seq));
    } else if (c.sequences[it->second].steps != seq.steps) {
      ++differing;
      differing_sessions.insert(seq.id);
      if (differing_names.size() < 20) differing_names.push_back(f.name);
    }
  }
  std::sort(c.sequences.begin(), c.sequences.end(), [](const Sequence& a, const Sequence& b) { return a.id < b.id; });
  report << "  " << views << " files (camera views), " << stats.frames << " frames, " << stats.segments
         << " segments\n  dropped by rule: " << stats.dropped_segments << " SIL segments (" << stats.dropped_frames
         << " frames)\n  merged by the segmentation rule: " << stats.merged
         << " segments equal to the one before them once SIL was dropped\n  " << c.sequences.size()
         << " (person, dish) sessions -> sequences; " << (views - c.sequences.size())
         << " further views of a session not used (the view whose file name sorts first is the sequence); "
         << differing << " of them, in " << differing_sessions.size() << " sessions, differ from the view used:";
  for (const std::string& n : differing_names) report << " " << n;
  report << "\n  " << c.steps() << " steps, " << pairs.size() << " distinct (verb, object) labels\n";
  return c;
}

Corpus import_50salads(const std::string& src, std::ostream& report) {
  report << "import 50salads " << src << "\n";
  const std::set<std::string> allowed = load_mapping(src);
  std::vector<FrameFile> files = load_frame_files(src, report);
  Corpus c;
  c.source = src;
  FrameImport stats;
  std::map<std::pair<std::string, std::string>, std::string> pairs;
  for (const FrameFile& f : files) {
    const std::string id = strip_txt(f.name);
    const std::vector<std::string> p = split(id, '-');
    if (p.size() != 3 || p[0] != "rgb" || p[1].empty() || p[2].empty()) {
      throw CorpusError(f.display + ": a 50 Salads file name is rgb-<person>-<take>.txt");
    }
    Sequence seq = frames_to_sequence(
        f, allowed,
        [&](const std::string& label, Step& step) {
          if (label == "action_start" || label == "action_end") return 0;
          auto [verb, object] = salads_label(label);
          if (verb.empty()) return -1;
          step = Step{verb, object};
          check_injective(pairs, label, step, f.display);
          return 1;
        },
        stats);
    seq.id = id;
    seq.task = "salad";
    seq.group = p[1];
    c.sequences.push_back(std::move(seq));
  }
  report << "  " << files.size() << " files, " << stats.frames << " frames, " << stats.segments
         << " segments\n  dropped by rule: " << stats.dropped_segments << " action_start/action_end segments ("
         << stats.dropped_frames << " frames)\n  merged by the segmentation rule: " << stats.merged << "\n  "
         << c.sequences.size() << " sequences, " << c.steps() << " steps, one task `salad`\n";
  return c;
}

Corpus import_egtea(const std::string& src, std::ostream& report) {
  report << "import egtea " << src << "\n";
  std::string path = src;
  for (const char* rel : {"action_annotation/raw_annotations/action_labels.csv", "raw_annotations/action_labels.csv",
                          "action_labels.csv"}) {
    if (fs::is_regular_file(fs::path(src) / rel)) {
      path = (fs::path(src) / rel).string();
      break;
    }
  }
  if (!fs::is_regular_file(path)) throw CorpusError(src + ": no action_annotation/raw_annotations/action_labels.csv");
  struct Row {
    std::string session;
    long start = 0, end = 0, clip = 0;
    Step step;
  };
  std::vector<Row> rows;
  std::istringstream in(read_text(path));
  std::string line;
  std::size_t extra_nouns = 0, no_noun = 0;
  std::map<std::string, std::set<std::string>> spellings;  // normalised label -> raw strings
  for (long n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> f = split(line, ';');
    if (f.size() != 8) {
      throw error_at(path, n, std::string("a row has 8 `;`-separated fields, found ").append(std::to_string(f.size())));
    }
    for (std::string& s : f) s = trim(s);
    Row r;
    r.session = f[2];
    auto number = [&](const std::string& s, const char* what) {
      char* end = nullptr;
      const long v = std::strtol(s.c_str(), &end, 10);
      if (s.empty() || *end != '\0') throw error_at(path, n, std::string(what) + " must be a whole number, found `" + s + "`");
      return v;
    };
    r.clip = number(f[0], "the clip id");
    r.start = number(f[3], "the starting time");
    r.end = number(f[4], "the ending time");
    const std::vector<std::string> nouns = split(f[7], ',');
    if (nouns.size() > 1) ++extra_nouns;
    r.step.action = egtea_label(f[6]);
    r.step.object = egtea_label(nouns[0]);
    if (r.step.object.empty()) {
      r.step.object = "none";
      ++no_noun;
    }
    if (r.step.action.empty()) throw error_at(path, n, "empty verb");
    if (r.step.object == "unknown") r.step.object = "unknown_object";  // `unknown` is reserved by the tools
    for (const std::string& e : {check_label(r.step.action, "action"), check_label(r.step.object, "object"),
                                 check_id(r.session, "session")}) {
      if (!e.empty()) throw error_at(path, n, e);
    }
    spellings[r.step.action].insert(trim(f[6]));
    spellings["object " + r.step.object].insert(trim(nouns[0]));
    if (split(r.session, '-').size() != 3) {
      throw error_at(path, n, "a session name is <participant>-<recipe id>-<recipe>, found `" + r.session + "`");
    }
    rows.push_back(std::move(r));
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return std::tie(a.session, a.start, a.end, a.clip) < std::tie(b.session, b.start, b.end, b.clip);
  });
  Corpus c;
  c.source = src;
  std::size_t merged = 0;
  for (Row& r : rows) {
    if (c.sequences.empty() || c.sequences.back().id != r.session) {
      const std::vector<std::string> p = split(r.session, '-');
      Sequence s;
      s.id = r.session;
      s.group = p[0];
      s.task = p[2];
      if (std::string e = check_label(s.task, "task"); !e.empty()) throw CorpusError(path + ": session `" + r.session + "`: " + e);
      c.sequences.push_back(std::move(s));
    }
    if (!append_step(c.sequences.back(), std::move(r.step))) ++merged;
  }
  std::size_t folded = 0;
  for (const auto& [label, raw] : spellings) folded += raw.size() - 1;
  report << "  " << rows.size() << " action instances, " << c.sequences.size() << " sessions\n  "
         << extra_nouns << " instances name several nouns: the first is the object (the others are not used)\n  "
         << no_noun << " instances without a noun: object `none`\n  " << folded
         << " raw spellings folded onto another by the label normalisation (case, spaces)\n"
         << "  merged by the segmentation rule: " << merged << " instances equal to the one before them\n  "
         << c.steps() << " steps\n";
  return c;
}

Corpus import_epic(const std::string& src, std::ostream& report) {
  report << "import epic " << src << "\n";
  auto classes = [&](const char* file) {
    const std::string path = (fs::path(src) / file).string();
    std::map<long, std::string> names;
    std::set<std::string> used;
    std::istringstream in(read_text(path));
    std::string line;
    for (long n = 1; std::getline(in, line); ++n) {
      if (n == 1 || trim(line).empty()) continue;  // header
      const std::vector<std::string> f = split(line, ',');
      if (f.size() < 2) throw error_at(path, n, "a class row is `id,key,...`");
      char* end = nullptr;
      const long id = std::strtol(f[0].c_str(), &end, 10);
      if (f[0].empty() || *end != '\0') throw error_at(path, n, "the class id must be a whole number");
      std::string key = f[1];
      std::replace(key.begin(), key.end(), ':', '_');
      if (key == "unknown" || key == "nothing" || key == "none") key += "_class";
      if (std::string e = check_label(key, "class key"); !e.empty()) throw error_at(path, n, e);
      if (!used.insert(key).second) throw error_at(path, n, "class key `" + key + "` repeats");
      names[id] = key;
    }
    return names;
  };
  const auto verbs = classes("EPIC_100_verb_classes.csv");
  const auto nouns = classes("EPIC_100_noun_classes.csv");
  struct Row {
    std::string video;
    long start = 0, end = 0, index = 0;
    Step step;
  };
  std::vector<Row> rows;
  for (const char* file : {"rulstm_ek100/training.csv", "rulstm_ek100/validation.csv"}) {
    const std::string path = (fs::path(src) / file).string();
    std::istringstream in(read_text(path));
    std::string line;
    std::size_t count = 0;
    for (long n = 1; std::getline(in, line); ++n) {
      if (trim(line).empty()) continue;
      const std::vector<std::string> f = split(trim(line), ',');
      if (f.size() != 7) throw error_at(path, n, "a row has 7 fields (segment, video, start, end, verb, noun, action)");
      auto number = [&](const std::string& s, const char* what) {
        char* end = nullptr;
        const long v = std::strtol(s.c_str(), &end, 10);
        if (s.empty() || *end != '\0') throw error_at(path, n, std::string(what) + " must be a whole number, found `" + s + "`");
        return v;
      };
      Row r;
      r.video = f[1];
      r.start = number(f[2], "the start frame");
      r.end = number(f[3], "the end frame");
      const std::size_t us = f[0].find_last_of('_');
      r.index = us == std::string::npos ? 0 : number(f[0].substr(us + 1), "the segment number");
      const long v = number(f[4], "the verb class"), o = number(f[5], "the noun class");
      auto vi = verbs.find(v);
      auto oi = nouns.find(o);
      if (vi == verbs.end()) throw error_at(path, n, "unknown verb class " + f[4]);
      if (oi == nouns.end()) throw error_at(path, n, "unknown noun class " + f[5]);
      if (std::string e = check_id(r.video, "video"); !e.empty() || r.video.find('_') == std::string::npos) {
        throw error_at(path, n, e.empty() ? "a video id is <participant>_<number>" : e);
      }
      r.step = Step{vi->second, oi->second};
      rows.push_back(std::move(r));
      ++count;
    }
    report << "  " << path << ": " << count << " segments\n";
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return std::tie(a.video, a.start, a.end, a.index) < std::tie(b.video, b.start, b.end, b.index);
  });
  Corpus c;
  c.source = src;
  std::size_t merged = 0;
  for (Row& r : rows) {
    if (c.sequences.empty() || c.sequences.back().id != r.video) {
      if (!c.sequences.empty() && c.sequences.back().id > r.video) throw CorpusError(src + ": internal: unsorted");
      Sequence s;
      s.id = r.video;
      s.task = "kitchen";
      s.group = r.video.substr(0, r.video.find('_'));
      c.sequences.push_back(std::move(s));
    }
    if (!append_step(c.sequences.back(), std::move(r.step))) ++merged;
  }
  report << "  " << c.sequences.size() << " videos -> sequences (task `kitchen`: EPIC has no task labels)\n"
         << "  merged by the segmentation rule: " << merged << " segments equal to the one before them\n  "
         << c.steps() << " steps\n";
  return c;
}

Corpus import_dataset(const std::string& format, const std::string& src, std::ostream& report) {
  if (!fs::exists(src)) throw CorpusError(src + ": no such file or directory");
  Corpus c;
  if (format == "breakfast") c = import_breakfast(src, report);
  else if (format == "egtea") c = import_egtea(src, report);
  else if (format == "50salads") c = import_50salads(src, report);
  else if (format == "epic") c = import_epic(src, report);
  else throw CorpusError("unknown import format `" + hal::excerpt(format) + "` (breakfast, egtea, 50salads, epic)");
  // A corpus of no sequence trains nothing: an empty or wrong annotation file, not a result.
  if (c.sequences.empty()) throw CorpusError(src + ": no sequence found in the " + format + " annotations");
  return c;
}

}  // namespace taskrec::corpus
