// The pbrt parser: every directive form, every parameter type, Include and Import, and the
// syntax errors (with FILE:LINE:COL) and warnings it reports.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "io/pbrt_parser.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

struct Recorder : PbrtTarget {
  std::vector<Directive> got;
  std::vector<std::string> events;
  void directive(Directive& d) override {
    events.push_back(d.name);
    got.push_back(d);
  }
  void begin_import(const FileLoc&) override { events.push_back("<import"); }
  void end_import(const FileLoc&) override { events.push_back("import>"); }
};

struct PbrtParserTest : ::testing::Test {
  fs::path dir = test::temp_dir("pbrt-parser");
  Recorder rec;
  PbrtDiagnostics diag{false};
  PbrtParser parser{rec, diag};  // owns the file names that locations point to

  void write(const std::string& name, const std::string& text) {
    fs::create_directories((dir / name).parent_path());
    std::ofstream(dir / name) << text;
  }
  void parse(const std::string& text) { parser.parse_text(text, (dir / "s.pbrt").string()); }
  std::string error(const std::string& text) {
    try {
      parse(text);
    } catch (const InputError& e) {
      std::string m = e.what();
      std::string prefix = dir.string() + "/";
      return m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m;
    }
    return "";
  }
  const Param& param(size_t d, size_t i) { return rec.got.at(d).params.params.at(i); }
};

TEST_F(PbrtParserTest, DirectiveForms) {
  parse(R"(AttributeBegin Translate 1 2 3 Rotate 90 0 0 1 LookAt 0 0 0 0 0 1 0 1 0
Transform [1 0 0 0 0 1 0 0 0 0 1 0 4 5 6 1] ConcatTransform [ 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 ]
CoordinateSystem "cam" ActiveTransform EndTime Texture "t" "spectrum" "checkerboard" "float uscale" 4
MediumInterface "a" "b" MediumInterface "c" Option "bool disablepixeljitter" true
Shape "sphere" "float radius" 2 AttributeEnd)");
  std::vector<std::string> names = {"AttributeBegin", "Translate", "Rotate", "LookAt", "Transform", "ConcatTransform",
                                    "CoordinateSystem", "ActiveTransform", "Texture", "MediumInterface", "MediumInterface",
                                    "Option", "Shape", "AttributeEnd"};
  EXPECT_EQ(rec.events, names);
  EXPECT_EQ(rec.got[1].numbers, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(rec.got[3].numbers.size(), 9u);
  EXPECT_EQ(rec.got[4].numbers.size(), 16u);
  EXPECT_EQ(rec.got[4].numbers[12], 4);
  EXPECT_EQ(rec.got[6].strings, (std::vector<std::string>{"cam"}));
  EXPECT_EQ(rec.got[7].strings, (std::vector<std::string>{"EndTime"}));
  EXPECT_EQ(rec.got[8].strings, (std::vector<std::string>{"t", "spectrum", "checkerboard"}));
  EXPECT_EQ(rec.got[9].strings.size(), 2u);
  EXPECT_EQ(rec.got[10].strings.size(), 1u);
  EXPECT_EQ(rec.got[11].params.params.at(0).bools, std::vector<bool>{true});
  EXPECT_EQ(rec.got[12].strings[0], "sphere");
  EXPECT_EQ(rec.got[12].loc.line, 5);
  EXPECT_EQ(rec.got[12].loc.col, 1);
}

TEST_F(PbrtParserTest, EveryParameterType) {
  parse(R"(Shape "x" "integer i" [1 -2] "float f" 0.5 "point2 a" [1 2] "vector2 b" [3 4]
 "point3 c" [1 2 3] "point d" [1 2 3] "vector3 e" [0 0 1] "vector g" [1 0 0] "normal3 n" [0 1 0] "normal m" [0 0 1]
 "rgb r" [0.1 0.2 0.3] "color k" [1 1 1] "spectrum s" [400 0.5 700 0.8] "spectrum t" "metal-Cu-eta"
 "blackbody bb" 6500 "bool yes" true "bool no" "false" "string str" "hello" "texture tex" "wood")");
  ASSERT_EQ(rec.got.size(), 1u);
  const auto& ps = rec.got[0].params.params;
  ASSERT_EQ(ps.size(), 19u);
  std::vector<ParamType> types = {ParamType::kInteger, ParamType::kFloat,   ParamType::kPoint2,  ParamType::kVector2,
                                  ParamType::kPoint3,  ParamType::kPoint3,  ParamType::kVector3, ParamType::kVector3,
                                  ParamType::kNormal,  ParamType::kNormal,  ParamType::kRgb,     ParamType::kRgb,
                                  ParamType::kSpectrum, ParamType::kSpectrum, ParamType::kBlackbody, ParamType::kBool,
                                  ParamType::kBool,    ParamType::kString,  ParamType::kTexture};
  for (size_t i = 0; i < types.size(); ++i) EXPECT_EQ(ps[i].type, types[i]) << ps[i].name;
  EXPECT_EQ(ps[0].numbers, (std::vector<double>{1, -2}));
  EXPECT_EQ(ps[1].numbers, std::vector<double>{0.5});
  EXPECT_EQ(ps[12].numbers.size(), 4u);
  EXPECT_EQ(ps[13].strings, std::vector<std::string>{"metal-Cu-eta"});
  EXPECT_EQ(ps[15].bools, std::vector<bool>{true});
  EXPECT_EQ(ps[16].bools, std::vector<bool>{false});
  EXPECT_EQ(ps[17].strings, std::vector<std::string>{"hello"});
  EXPECT_EQ(ps[18].strings, std::vector<std::string>{"wood"});
  EXPECT_EQ(ps[2].loc.line, 1);
  EXPECT_EQ(ps[4].loc.line, 2);
  EXPECT_EQ(ps[4].loc.col, 2);
  EXPECT_EQ(ps[5].declaration(), "point3 d");
}

TEST_F(PbrtParserTest, TypedParameterLookups) {
  parse(R"(Shape "x" "integer n" 3 "float f" [2] "string s" "a" "point3 P" [0 0 0 1 1 1] "bool b" false)");
  const ParamList& p = rec.got[0].params;
  EXPECT_EQ(p.get_int("n", 0), 3);
  EXPECT_EQ(p.get_float("n", 0), 3.0);  // integers serve as floats
  EXPECT_EQ(p.get_float("f", 0), 2.0);
  EXPECT_EQ(p.get_float("absent", 7), 7.0);
  EXPECT_EQ(p.get_string("s", ""), "a");
  EXPECT_EQ(p.get_vec3s("P").size(), 2u);
  EXPECT_FALSE(p.get_bool("b", true));
  try {
    p.get_int("f", 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("parameter \"f\" must be of type integer, not float"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p.get_string("f", ""), InputError);
}

TEST_F(PbrtParserTest, ParameterErrorsNameTheirPlace) {
  EXPECT_EQ(error("Shape \"sphere\"\n  \"real radius\" 1"), "s.pbrt:2:3: error: unknown parameter type \"real\" in \"real radius\"");
  EXPECT_EQ(error("Shape \"sphere\" \"radius\" 1"), "s.pbrt:1:16: error: expected a parameter declaration \"type name\", not \"radius\"");
  EXPECT_EQ(error("Shape \"trianglemesh\" \"point3 P\" [ 0 0 0 1 0 0\n0 1 0\nShape \"sphere\""),
            "s.pbrt:3:1: error: missing ']': the '[' at 1:33 is not closed before 'Shape'");
  EXPECT_EQ(error("Shape \"sphere\" \"float radius\" [ 1"), "s.pbrt:1:34: error: missing ']': the '[' at 1:31 is not closed before the end of the file");
  EXPECT_EQ(error("Shape \"sphere\" \"float radius\" WorldBegin"), "s.pbrt:1:31: error: parameter \"float radius\" has no value (found 'WorldBegin')");
  EXPECT_EQ(error("Shape \"sphere\" \"float radius\" \"big\""), "s.pbrt:1:16: error: \"float radius\" takes numbers");
  EXPECT_EQ(error("Material \"diffuse\" \"rgb reflectance\" [1 0]"), "s.pbrt:1:20: error: \"rgb reflectance\" needs 3 numbers (a multiple of 3 for a list of colours), not 2");
  EXPECT_EQ(error("Shape \"s\" \"point3 P\" [1 0]"), "s.pbrt:1:11: error: \"point3 P\" needs a multiple of 3 numbers, not 2");
  EXPECT_EQ(error("Shape \"s\" \"integer n\" 1.5"), "s.pbrt:1:11: error: \"integer n\": 1.5 is not an integer");
  EXPECT_EQ(error("Shape \"s\" \"bool b\" \"yes\""), "s.pbrt:1:11: error: \"bool b\" takes true or false");
  EXPECT_EQ(error("Shape \"s\" \"string s\" 1"), "s.pbrt:1:11: error: \"string s\" takes strings in quotes");
  EXPECT_EQ(error("LightSource \"point\" \"blackbody I\" [6500 1]"),
            "s.pbrt:1:21: error: \"blackbody I\" needs one number (the temperature in kelvin), not 2");
  EXPECT_EQ(error("LightSource \"point\" \"spectrum I\" [400 1 500]"),
            "s.pbrt:1:21: error: \"spectrum I\" takes wavelength-value pairs; 3 numbers were given");
}

TEST_F(PbrtParserTest, DirectiveErrorsNameTheirPlace) {
  EXPECT_EQ(error("Translate 1 2"), "s.pbrt:1:14: error: Translate expects 3 numbers; found the end of the file");
  EXPECT_EQ(error("\nTranslate 1 2 \"x\""), "s.pbrt:2:15: error: Translate expects 3 numbers; found \"x\"");
  EXPECT_EQ(error("Transform 1 0 0 0"), "s.pbrt:1:11: error: Transform expects '[' and 16 numbers; found '1'");
  EXPECT_EQ(error("Transform [1 0 0 0]"), "s.pbrt:1:11: error: Transform expects 16 numbers, not 4");
  EXPECT_EQ(error("ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 Shape"),
            "s.pbrt:1:50: error: missing ']': the '[' at 1:17 is not closed before 'Shape'");
  EXPECT_EQ(error("Shape sphere"), "s.pbrt:1:7: error: Shape expects a type in quotes, not 'sphere'");
  EXPECT_EQ(error("NamedMaterial"), "s.pbrt:1:14: error: NamedMaterial expects a name in quotes, not the end of the file");
  EXPECT_EQ(error("\"float x\" 1"), "s.pbrt:1:1: error: expected a directive, not \"float x\"");
  EXPECT_EQ(error("WorldBegin\n  [ 1 ]"), "s.pbrt:2:3: error: expected a directive, not '['");
}

TEST_F(PbrtParserTest, UnknownDirectiveIsAWarningAndItsArgumentsAreSkipped) {
  parse("WorldBegin\nFrobnicate \"x\" [ 1 2 Shape ] \"bool b\" true 3\nShape \"sphere\"\n");
  EXPECT_EQ(rec.events, (std::vector<std::string>{"WorldBegin", "Shape"}));
  ASSERT_EQ(diag.warnings().size(), 1u);
  EXPECT_EQ(diag.warnings()[0], (dir / "s.pbrt").string() + ":2: warning: unknown directive 'Frobnicate' was skipped");
}

TEST_F(PbrtParserTest, IncludeAndImportAreRelativeToTheIncludingFile) {
  write("parts/a.pbrt", "Include \"b.pbrt\"\nShape \"a\"\n");
  write("parts/b.pbrt", "Shape \"b\"\n");
  write("c.pbrt", "Shape \"c\"\n");
  parse("Include \"parts/a.pbrt\" Import \"c.pbrt\" Shape \"main\"");
  EXPECT_EQ(rec.events, (std::vector<std::string>{"Shape", "Shape", "<import", "Shape", "import>", "Shape"}));
  EXPECT_EQ(rec.got[0].strings[0], "b");
  EXPECT_EQ(rec.got[0].loc.name(), (dir / "parts/b.pbrt").string());
  EXPECT_EQ(rec.got[1].loc.line, 2);
  EXPECT_EQ(rec.got[3].strings[0], "main");
}

TEST_F(PbrtParserTest, IncludeFallsBackToTheMainFilesFolder) {
  write("geometry/mesh.pbrt", "Include \"geometry/shared.pbrt\"\n");
  write("geometry/shared.pbrt", "Shape \"shared\"\n");
  parse("Include \"geometry/mesh.pbrt\"");
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].strings[0], "shared");
}

TEST_F(PbrtParserTest, IncludeErrors) {
  write("a.pbrt", "\n  Include \"b.pbrt\"\n");
  write("b.pbrt", "Include \"a.pbrt\"\n");
  std::string a = (dir / "a.pbrt").string(), b = (dir / "b.pbrt").string();
  EXPECT_EQ(error("Include \"a.pbrt\""), "b.pbrt:1:1: error: Include would start an include cycle: " + a + " -> " + b + " -> " + a);
  write("self.pbrt", "Import \"self.pbrt\"");
  EXPECT_EQ(error("Include \"self.pbrt\"").rfind("self.pbrt:1:1: error: Import would start an include cycle", 0), 0u);
  EXPECT_EQ(error("\n Include \"missing.pbrt\""), "s.pbrt:2:2: error: Include: cannot open \"" + (dir / "missing.pbrt").string() + "\"");
  // A chain of distinct files deeper than 32.
  for (int i = 0; i < 40; ++i) write("deep" + std::to_string(i) + ".pbrt", "Include \"deep" + std::to_string(i + 1) + ".pbrt\"\n");
  write("deep40.pbrt", "");
  EXPECT_EQ(error("Include \"deep0.pbrt\""), "deep30.pbrt:1:1: error: Include nested more than 32 files deep");
  // An error inside an included file names that file.
  write("bad.pbrt", "Shape \"sphere\" \"float radius\" [ 1\n");
  EXPECT_EQ(error("Include \"bad.pbrt\""), "bad.pbrt:2:1: error: missing ']': the '[' at 1:31 is not closed before the end of the file");
}

TEST_F(PbrtParserTest, IncludesThatMultiplyWithoutACycleAreBounded) {
  // Each file includes the next ten times: a million inclusions by the sixth, none a cycle.
  for (int i = 0; i < 6; ++i) {
    std::string text;
    for (int k = 0; k < 10; ++k) text += "Include \"bomb" + std::to_string(i + 1) + ".pbrt\"\n";
    write("bomb" + std::to_string(i) + ".pbrt", text);
  }
  write("bomb6.pbrt", "Shape \"s\"\n");
  EXPECT_NE(error("Include \"bomb0.pbrt\"").find(": error: Include: the scene reads more than 100000 files"), std::string::npos);
  // A device would never end.
  EXPECT_EQ(error("Include \"/dev/zero\""), "s.pbrt:1:1: error: Include: \"/dev/zero\" is not a regular file");
}

TEST_F(PbrtParserTest, RecordsTheTextOfEveryFile) {
  write("inc.pbrt", "Shape \"i\"\n");
  Recorder r;
  PbrtParser parser(r, diag);
  parser.parse_text("Include \"inc.pbrt\"\n", (dir / "s.pbrt").string());
  EXPECT_EQ(parser.all_text(), "Include \"inc.pbrt\"\nShape \"i\"\n");
}

}  // namespace
}  // namespace tray
