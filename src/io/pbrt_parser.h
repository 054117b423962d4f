// The syntax of pbrt-v4 scene files: directives with their positional arguments and parameter
// lists, handed one by one to a PbrtTarget, which gives them their meaning. The parser follows
// Include and Import itself (relative to the including file, then to the main file's folder),
// refusing cycles, nesting deeper than 32 files, more than 100000 inclusions and more than 1 GiB
// of text in all.
//
// Errors in the syntax throw InputError "FILE:LINE:COL: error: ..."; an unknown directive is a
// warning, and everything up to the next directive is skipped.
#pragma once
#include <deque>
#include <string>
#include <vector>

#include "io/pbrt_params.h"

namespace tray {

struct Directive {
  std::string name;
  FileLoc loc;
  std::vector<double> numbers;       // Translate 1 2 3, Transform [16 numbers], ...
  std::vector<std::string> strings;  // Shape "sphere", Texture "name" "spectrum" "imagemap", ...
  ParamList params;
};

class PbrtTarget {
 public:
  virtual ~PbrtTarget() = default;
  virtual void directive(Directive& d) = 0;
  // An imported file's changes to the graphics state end with the file.
  virtual void begin_import(const FileLoc&) {}
  virtual void end_import(const FileLoc&) {}
};

class PbrtParser {
 public:
  static constexpr int kMaxIncludeDepth = 32;
  // Every Include and Import counts, also of a file read before; the bytes are the files' total.
  static constexpr size_t kMaxFiles = 100000;
  static constexpr size_t kMaxTotalBytes = size_t(1) << 30;

  PbrtParser(PbrtTarget& target, PbrtDiagnostics& diag) : m_target(target), m_diag(diag) {}

  // Parses the scene file at `path` (and the files it includes).
  void parse_file(const std::string& path);
  // Parses scene text already in memory; `path` names it, and includes are relative to it.
  void parse_text(const std::string& text, const std::string& path);

  // The bytes of every file read, in the order they were read (to identify the scene).
  const std::string& all_text() const { return m_all_text; }
  std::string take_all_text() { return std::move(m_all_text); }
  // The folder of the main file: pbrt resolves other files relative to it.
  const std::string& main_folder() const { return m_main_folder; }
  // A stable copy of a file name, for locations.
  const std::string* intern(const std::string& name);

 private:
  void parse(const std::string& text, const std::string& path, const FileLoc& included_from);
  void include(const Directive& d, bool import);
  std::string resolve(const std::string& name, const std::string& including_file) const;

  PbrtTarget& m_target;
  PbrtDiagnostics& m_diag;
  std::deque<std::string> m_names;
  std::vector<std::string> m_stack;  // canonical paths of the files being parsed
  std::vector<const std::string*> m_stack_names;
  std::string m_all_text;
  size_t m_files = 0;
  std::string m_main_folder;
};

}  // namespace tray
