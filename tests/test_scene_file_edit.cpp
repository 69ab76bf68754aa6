// scene::editSceneText: a scene saved into its own file edits only the changed values. Every
// test compares the edited text line by line with the original (what may differ is spelled out)
// and parses it back, comparing with the scene that was saved.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene_file_edit.h"
#include "scene/scene_parser.h"

namespace gt::scene {
namespace {
namespace fs = std::filesystem;

const fs::path kExamples = GT_EXAMPLES_DIR;

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The index of the first line equal to `line` at or after `from`.
std::size_t find(const std::vector<std::string>& lines, const std::string& line,
                 std::size_t from = 0) {
  for (std::size_t i = from; i < lines.size(); ++i)
    if (lines[i] == line) return i;
  ADD_FAILURE() << "no line '" << line << "'";
  return lines.size();
}

// The line of `key = ...` in the section whose header is lines[header].
std::size_t keyLine(const std::vector<std::string>& lines, std::size_t header,
                    const std::string& key) {
  for (std::size_t i = header + 1; i < lines.size() && lines[i].rfind('[', 0) != 0; ++i)
    if (lines[i].rfind(key + " = ", 0) == 0) return i;
  ADD_FAILURE() << "no " << key << " after '" << lines[header] << "'";
  return lines.size();
}

// The last key line of the section whose header is lines[header].
std::size_t lastKeyLine(const std::vector<std::string>& lines, std::size_t header) {
  std::size_t last = header;
  for (std::size_t i = header + 1; i < lines.size() && (lines[i].empty() || lines[i][0] != '[');
       ++i)
    if (!lines[i].empty() && lines[i][0] != '#') last = i;
  return last;
}

Scene withoutSource(Scene s) {
  s.sourcePath.clear();
  s.sourceText.clear();
  return s;
}

// The edit, checked to read back as `scene` from the folder of `file`.
std::string edited(const std::string& text, const Scene& scene, const fs::path& file) {
  const fs::path dir = fs::absolute(file).parent_path();
  const std::string out = editSceneText(text, scene, file.string(), dir);
  const Scene back = parseScene(out, file.string(), {}, dir);
  EXPECT_EQ(toToml(back), toToml(scene));  // readable when it fails
  EXPECT_EQ(withoutSource(back), withoutSource(scene));
  return out;
}

class ExampleScene : public ::testing::TestWithParam<const char*> {
 protected:
  fs::path file() const { return kExamples / GetParam(); }
};

TEST_P(ExampleScene, ACameraEditRewritesOnlyTheEditedValues) {
  const Scene loaded = loadScene(file());
  Scene s = loaded;
  s.camera.position = glm::dvec3(-2500.5, -7100.25, 8200.0);
  s.camera.fov = 33.5;
  const std::vector<std::string> before = linesOf(loaded.sourceText);
  std::vector<std::string> expected = before;
  const std::size_t camera = find(before, "[camera]");
  expected[keyLine(before, camera, "position")] = "position = [ -2500.5, -7100.25, 8200.0 ]";
  expected[keyLine(before, camera, "fov")] = "fov = 33.5";
  EXPECT_EQ(linesOf(edited(loaded.sourceText, s, file())), expected);
}

TEST_P(ExampleScene, AGlyphEditChangesItsValueAndAddsAMissingKeyToItsTable) {
  const Scene loaded = loadScene(file());
  Scene s = loaded;
  s.glyphs.size = 95.5;    // in the file
  s.glyphs.opacity = 0.5;  // not in the file: added after [glyphs]'s last key
  const std::vector<std::string> before = linesOf(loaded.sourceText);
  std::vector<std::string> expected = before;
  const std::size_t glyphs = find(before, "[glyphs]");
  expected[keyLine(before, glyphs, "size")] = "size = 95.5";
  expected.insert(expected.begin() + static_cast<std::ptrdiff_t>(lastKeyLine(before, glyphs)) + 1,
                  "opacity = 0.5");
  EXPECT_EQ(linesOf(edited(loaded.sourceText, s, file())), expected);
}

TEST_P(ExampleScene, AKeyOfATableTheFileLacksGoesIntoANewTableAtTheEnd) {
  const Scene loaded = loadScene(file());
  Scene s = loaded;
  s.preview.ssao.samples = 12;
  s.preview.ssao.exaggeration = 2.5;
  const std::string out = edited(loaded.sourceText, s, file());
  ASSERT_EQ(out.substr(0, loaded.sourceText.size()), loaded.sourceText);
  // One table, its keys in toToml's (alphabetical) order.
  EXPECT_EQ(out.substr(loaded.sourceText.size()),
            "\n[preview.ssao]\nexaggeration = 2.5\nsamples = 12\n");
}

TEST_P(ExampleScene, AnUnchangedSceneKeepsTheFileByteForByte) {
  const Scene loaded = loadScene(file());
  EXPECT_EQ(edited(loaded.sourceText, loaded, file()), loaded.sourceText);
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleScene, ::testing::Values("quake.toml", "basin.toml"));

TEST(SceneFileEdit, ACommentOnTheLineOfAnEditedKeyStays) {
  const std::string text =
      "format = 1\n"
      "[camera]\n"
      "position = [1.0, 2.0, 3.0]  # the eye, north-west\n"
      "look_at = [0.0, 0.0, 0.0]\n"
      "fov = 30 # wide\n"
      "[data]\n"
      "dims = [4, 4, 4]\n";
  const fs::path file = fs::temp_directory_path() / "comment.toml";
  Scene s = parseScene(text, file.string(), {}, file.parent_path());
  s.camera.position = glm::dvec3(4.0, -5.0, 6.25);
  s.camera.fov = 42.0;
  const std::vector<std::string> lines = linesOf(edited(text, s, file));
  std::vector<std::string> expected = linesOf(text);
  expected[2] = "position = [ 4.0, -5.0, 6.25 ]  # the eye, north-west";
  expected[4] = "fov = 42.0 # wide";
  EXPECT_EQ(lines, expected);
}

TEST(SceneFileEdit, InlineTablesAndMultiLineArraysAreEditedAsValues) {
  const std::string text =
      "format = 1\n"
      "camera = { position = [1.0, 2.0, 3.0], fov = 30 }  # inline\n"
      "[data]\n"
      "dims = [4, 4, 4]\n"
      "[glyphs]\n"
      "shape = \"arrow\"\n"
      "arrow = { shaft_ratio = 0.2 }\n"
      "[lighting.light]\n"
      "direction = [\n"
      "  -0.4,  # west\n"
      "  -0.6,\n"
      "  1.0,\n"
      "]  # towards the sun\n"
      "intensity = 0.5\n";
  const fs::path file = fs::temp_directory_path() / "inline.toml";
  Scene s = parseScene(text, file.string(), {}, file.parent_path());
  s.camera.fov = 45.0;
  s.camera.lookAt = glm::dvec3(0.5, 0.5, 0.0);  // not in the braces: added inside them
  s.glyphs.arrow.headLengthRatio = 0.75;
  s.lighting.light.direction = glm::dvec3(0.25, 0.0, 1.0);
  const std::vector<std::string> lines = linesOf(edited(text, s, file));
  const std::vector<std::string> expected = {
      "format = 1",
      "camera = { position = [1.0, 2.0, 3.0], fov = 45.0, look_at = [ 0.5, 0.5, 0.0 ] }  # inline",
      "[data]",
      "dims = [4, 4, 4]",
      "[glyphs]",
      "shape = \"arrow\"",
      "arrow = { shaft_ratio = 0.2, head_length_ratio = 0.75 }",
      "[lighting.light]",
      "direction = [ 0.25, 0.0, 1.0 ]  # towards the sun",
      "intensity = 0.5"};
  EXPECT_EQ(lines, expected);
}

TEST(SceneFileEdit, DottedKeysGetDottedKeysAndATableImpliedByItsSubTableGetsItsHeader) {
  const std::string text =
      "format = 1\n"
      "camera.fov = 30  # dotted\n"
      "data.dims = [4, 4, 4]\n"
      "\n"
      "[glyphs.arrow]  # [glyphs] itself is only implied\n"
      "shaft_ratio = 0.2\n";
  const fs::path file = fs::temp_directory_path() / "dotted.toml";
  Scene s = parseScene(text, file.string(), {}, file.parent_path());
  s.camera.lookAt = glm::dvec3(1.0, 2.0, 3.0);
  s.glyphs.jitter = 0.25;
  const std::vector<std::string> expected = {"format = 1",
                                             "camera.fov = 30  # dotted",
                                             "data.dims = [4, 4, 4]",
                                             "camera.look_at = [ 1.0, 2.0, 3.0 ]",
                                             "",
                                             "[glyphs.arrow]  # [glyphs] itself is only implied",
                                             "shaft_ratio = 0.2",
                                             "",
                                             "[glyphs]",
                                             "jitter = 0.25"};
  EXPECT_EQ(linesOf(edited(text, s, file)), expected);
}

TEST(SceneFileEdit, AnOptionalSetBackToItsDefaultLosesItsLine) {
  const std::string text =
      "format = 1\n"
      "[data]\n"
      "dims = [4, 4, 4]\n"
      "[glyphs]\n"
      "size = 3.0  # big\n"
      "color_range = [0.0, 2.0]\n"
      "opacity = 0.5\n";
  const fs::path file = fs::temp_directory_path() / "optional.toml";
  Scene s = parseScene(text, file.string(), {}, file.parent_path());
  s.glyphs.size.reset();
  s.glyphs.colorRange.reset();
  std::vector<std::string> expected = linesOf(text);
  expected.erase(expected.begin() + 4, expected.begin() + 6);
  EXPECT_EQ(linesOf(edited(text, s, file)), expected);
}

TEST(SceneFileEdit, ContextObjectsThatGoLoseTheirSectionsAndTheOthersStay) {
  const fs::path file = kExamples / "basin.toml";
  const Scene loaded = loadScene(file);
  const std::vector<std::string> before = linesOf(loaded.sourceText);
  const std::size_t iso = find(before, "[[context.isosurface]]");
  const std::size_t lattice = find(before, "[[context.lattice]]");
  const std::size_t slice = find(before, "[[context.slice]]");
  {
    SCOPED_TRACE("the lattice goes, the slice's opacity changes");
    Scene s = loaded;
    s.context.lattices.clear();
    s.context.slices[0].opacity = 0.25;
    std::vector<std::string> expected = before;
    expected.insert(expected.begin() + static_cast<std::ptrdiff_t>(lastKeyLine(before, slice)) + 1,
                    "opacity = 0.25");
    expected.erase(expected.begin() + static_cast<std::ptrdiff_t>(lattice),
                   expected.begin() + static_cast<std::ptrdiff_t>(slice));
    EXPECT_EQ(linesOf(edited(loaded.sourceText, s, file)), expected);
  }
  {
    SCOPED_TRACE("the isosurface goes");
    Scene s = loaded;
    s.context.isosurfaces.clear();
    std::vector<std::string> expected = before;
    expected.erase(expected.begin() + static_cast<std::ptrdiff_t>(iso),
                   expected.begin() + static_cast<std::ptrdiff_t>(lattice));
    EXPECT_EQ(linesOf(edited(loaded.sourceText, s, file)), expected);
  }
}

TEST(SceneFileEdit, ARelativePathIsRewrittenWhenSavedIntoAnotherFolder) {
  const std::string text =
      "format = 1\n[output]\nfile = \"out.png\"  # here\n[data]\ndims = [4, 4, 4]\n";
  const fs::path from = fs::temp_directory_path() / "from" / "s.toml";
  const fs::path to = fs::temp_directory_path() / "to" / "s.toml";
  const Scene s = parseScene(text, from.string(), {}, from.parent_path());
  EXPECT_EQ(edited(text, s, from), text);  // the same folder: nothing to do
  const std::vector<std::string> lines = linesOf(edited(text, s, to));
  EXPECT_EQ(lines[2], "file = \"" + (from.parent_path() / "out.png").string() + "\"  # here");
}

TEST(SceneFileEdit, AnEditTheTextCannotTakeInPlaceIsRefused) {
  // The print sets width and height; a width in pixels beside it is an error, so the edit must
  // not be written as one.
  const std::string text =
      "format = 1\n"
      "[output]\n"
      "print = { width = \"10in\", height = \"5in\", dpi = 100 }\n"
      "[data]\n"
      "dims = [4, 4, 4]\n";
  Scene s = parseScene(text, "print.toml");
  ASSERT_EQ(s.output.width, 1000);
  s.output.width = 640;
  try {
    editSceneText(text, s, "print.toml", {});
    ADD_FAILURE() << "no SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("does not read back"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("output.width"), std::string::npos) << e.what();
  }
}

// Random edits of what the window changes, on both examples: each reads back exactly, and no
// line of the file is touched except those of keys that changed.
TEST(SceneFileEdit, RandomEditsReadBackAndKeepEveryOtherLine) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const char* name : {"quake.toml", "basin.toml"}) {
    const fs::path file = kExamples / name;
    const Scene loaded = loadScene(file);
    const std::vector<std::string> before = linesOf(loaded.sourceText);
    for (int trial = 0; trial < 60; ++trial) {
      SCOPED_TRACE(std::string(name) + " trial " + std::to_string(trial));
      Scene s = loaded;
      const int edits = 1 + static_cast<int>(u(rng) * 4);
      std::vector<std::string> keys;  // the keys that may change
      for (int e = 0; e < edits; ++e) {
        switch (static_cast<int>(u(rng) * 10)) {
          case 0:
            s.camera.position = glm::dvec3(u(rng), u(rng), u(rng)) * 1e4;
            keys.push_back("position");
            break;
          case 1:
            s.camera.fov = 10.0 + 100.0 * u(rng);
            keys.push_back("fov");
            break;
          case 2:
            s.glyphs.jitter = 0.5 * u(rng);
            keys.push_back("jitter");
            break;
          case 3:
            s.glyphs.shape = GlyphShape::Comet;
            s.glyphs.dipole = defaultDipole(GlyphShape::Comet);
            keys.push_back("shape");
            break;
          case 4:
            s.glyphs.colorRange = glm::dvec2(0.0, u(rng));
            keys.push_back("color_range");
            break;
          case 5:
            s.glyphs.colorRange.reset();
            keys.push_back("color_range");
            break;
          case 6:
            s.lighting.ao.samples = static_cast<int>(u(rng) * 64);
            keys.push_back("samples");
            break;
          case 7:
            s.lighting.light.direction = glm::dvec3(u(rng), -u(rng), 1.0);
            keys.push_back("direction");
            break;
          case 8:
            s.preview.ssao.method = SsaoMethod::Thesis;
            keys.push_back("method");
            break;
          default:
            s.data.time = u(rng);
            keys.push_back("time");
            break;
        }
      }
      const std::vector<std::string> after = linesOf(edited(loaded.sourceText, s, file));
      // The longest common subsequence of the lines: every original line outside it was the
      // `key = value` line of a key the edit changed.
      const std::size_t n = before.size(), m = after.size();
      std::vector<std::vector<std::size_t>> common(n + 1, std::vector<std::size_t>(m + 1, 0));
      for (std::size_t i = n; i-- > 0;)
        for (std::size_t j = m; j-- > 0;)
          common[i][j] = before[i] == after[j] ? common[i + 1][j + 1] + 1
                                               : std::max(common[i + 1][j], common[i][j + 1]);
      for (std::size_t i = 0, j = 0; i < n;) {
        if (j < m && before[i] == after[j]) {
          ++i;
          ++j;
        } else if (j < m && common[i][j + 1] >= common[i + 1][j]) {
          ++j;
        } else {
          const std::string key = before[i].substr(0, before[i].find(" = "));
          EXPECT_NE(before[i].find(" = "), std::string::npos) << "lost '" << before[i] << "'";
          EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end())
              << "changed '" << before[i] << "', which no edit touched";
          ++i;
        }
      }
    }
  }
}

}  // namespace
}  // namespace gt::scene
