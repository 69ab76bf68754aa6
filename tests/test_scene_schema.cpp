// The scene schema (scene/scene_schema.h) against the parser: every row and every enum value
// is set in a file, read back into its member, written by toToml and read again; and every
// section's unknown-key message lists exactly the table's keys, so the parser can accept no key
// that the table (and so the docs and the preview) lacks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "scene/scene_parser.h"
#include "scene/scene_schema.h"

namespace gt::scene {
namespace {

// A TOML document built table by table, so lines for one table never land in another.
struct Document {
  std::map<std::string, std::vector<std::string>> tables;  // "" is the top level
  std::string arrayTable;                                  // "[[path]]" written last, once

  void add(const std::string& table, const std::string& line) { tables[table].push_back(line); }
  std::string text() const {
    std::string out;
    for (const auto& [table, lines] : tables) {
      if (!table.empty())
        out += (table == arrayTable ? "[[" + table + "]]" : "[" + table + "]") + "\n";
      for (const std::string& line : lines) out += line + "\n";
    }
    return out;
  }
};

// Where a section lives in a file and what else the file needs for its keys to be valid.
struct Place {
  std::string table;                                              // "" for the top level
  bool array = false;                                             // [[table]]
  std::vector<std::pair<std::string, std::string>> context = {};  // (table, line) always present
};

// Numbers inside the row's range, and each closed end.
std::vector<double> sampleNumbers(const Interval& r) {
  std::vector<double> out;
  if (r.twoSided())
    out.push_back(r.lo + 0.3 * (r.hi - r.lo));
  else if (std::isfinite(r.lo))
    out.push_back(r.lo + 1.5);
  else if (std::isfinite(r.hi))
    out.push_back(r.hi - 1.5);
  else
    out.push_back(-2.5);
  if (std::isfinite(r.lo) && !r.loOpen) out.push_back(r.lo);
  if (std::isfinite(r.hi) && !r.hiOpen) out.push_back(r.hi);
  return out;
}

std::string number(double v) {
  return formatNumber(v);  // TOML takes an integer where a number is expected
}

// Vectors of increasing components within the range: (a, a + d, a + 2d).
std::string vector(const Interval& r, int n) {
  const double a = sampleNumbers(r).front();
  const double d = r.twoSided() ? 0.1 * (r.hi - r.lo) : 1.0;
  std::string out = "[";
  for (int i = 0; i < n; ++i)
    out += (i ? ", " : "") + number(r.twoSided() ? a + i * d * 0.5 : a + i * d);
  return out + "]";
}

// The values the walk sets for a row, as TOML text; special rows get values their rules admit.
std::vector<std::string> samplesFor(const std::string& fullKey, const Key& k, const ValueRef& ref) {
  static const std::map<std::string, std::vector<std::string>> kSpecial = {
      {"output.file", {"\"a.png\"", "\"b.tif\"", "\"c.exr\""}},
      {"output.tile_size", {"16", "4096"}},
      {"colorbar.format", {"\"auto\"", "\"%.2f m/s\""}},
      {"colorbar.svg", {"\"legend.svg\""}},
      {"colorbar.pdf", {"\"legend.pdf\""}},
      {"context.plane.image", {"\"map.png\""}},
      {"glyphs.bezier", {"[[0, 0], [0.4, 0.9], [1, 1]]"}},
      {"glyphs.rings.intervals", {"[[0.1, 0.2], [0.5, inf]]"}},
      {"data.source", {"\"quake\""}},  // the other sources: their own sections' walks
      {"data.columns", {"[\"x\", \"y\", \"z\", \"vx\", \"vy\", \"vz\", \"m\"]"}},
      {"data.file", {"\"v_%03d.bin\""}},
      {"data.files", {"[\"vx.bin\", \"vy.bin\", \"vz.bin\"]"}},
  };
  if (const auto it = kSpecial.find(fullKey); it != kSpecial.end()) return it->second;
  std::vector<std::string> out;
  std::visit(
      [&](auto p) {
        using P = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<decltype(p), EnumRef>) {
          for (const std::string_view name : *p.names)
            out.push_back("\"" + std::string(name) + "\"");
        } else if constexpr (std::is_same_v<P, bool>) {
          out = {"true", "false"};
        } else if constexpr (std::is_integral_v<P> ||
                             std::is_same_v<P, std::optional<std::int64_t>>) {
          out = {std::to_string(k.integers.lo), std::to_string(k.integers.hi)};
        } else if constexpr (std::is_same_v<P, double> ||
                             std::is_same_v<P, std::optional<double>>) {
          for (const double v : sampleNumbers(k.range)) out.push_back(number(v));
        } else if constexpr (std::is_same_v<P, glm::dvec2> ||
                             std::is_same_v<P, std::optional<glm::dvec2>>) {
          out.push_back(vector(k.range, 2));
        } else if constexpr (std::is_same_v<P, glm::dvec3> ||
                             std::is_same_v<P, std::optional<glm::dvec3>>) {
          out.push_back(vector(k.range, 3));
        } else if constexpr (std::is_same_v<P, glm::ivec3>) {
          out = {"[2, 3, 4]", "[" + std::to_string(k.integers.lo) + ", 1, 1]"};
        } else if constexpr (std::is_same_v<P, std::vector<std::string>>) {
          out.push_back("[\"/x\", \"/y\", \"/z\"]");
        } else if (k.stringChoices != nullptr) {
          for (const std::string& name : k.stringChoices()) out.push_back("\"" + name + "\"");
        } else {
          out.push_back("\"a_name\"");
        }
      },
      ref);
  return out;
}

// Extra lines a key's sample needs to be valid (its rules involve another key).
std::vector<std::pair<std::string, std::string>> needs(const std::string& fullKey) {
  static const std::map<std::string, std::vector<std::pair<std::string, std::string>>> kNeeds = {
      {"output.tiled", {{"output", "file = \"t.exr\""}}},
      {"output.pixel_type=\"uint8\"", {{"output", "file = \"t.png\""}}},
      {"output.pixel_type=\"uint16\"", {{"output", "file = \"t.tif\""}}},
      {"output.pixel_type=\"half\"", {{"output", "file = \"t.exr\""}}},
      {"output.pixel_type=\"float\"", {{"output", "file = \"t.exr\""}}},
      {"camera.view_height", {{"camera", "projection = \"orthographic\""}}},
      {"camera.keyframe.view_height", {{"camera", "projection = \"orthographic\""}}},
      {"animation.data_time", {{"animation", "duration = 1"}}},
      {"data.vp", {{"data", "vs = 1.0"}}},
      {"data.basin.vs_surface",
       {{"data.basin", "vs_floor = 1e8"}, {"data.basin", "vs_rock = 2e8"}}},
      {"data.basin.vs_floor",
       {{"data.basin", "vs_surface = 1e-3"}, {"data.basin", "vs_rock = 2e8"}}},
      {"data.basin.vs_rock",
       {{"data.basin", "vs_surface = 1e-6"}, {"data.basin", "vs_floor = 1e-3"}}},
      {"glyphs.arrow.shaft_ratio", {{"glyphs.arrow", "head_radius_ratio = 1.0"}}},
      {"glyphs.arrow.head_radius_ratio", {{"glyphs.arrow", "shaft_ratio = 0.001"}}},
      {"glyphs.halo.units", {{"output", "dpi = 300"}}},
      {"context.axes.font_units", {{"output", "dpi = 300"}}},
      {"annotate.text.units", {{"output", "dpi = 300"}}},
      {"annotate.scalebar.units", {{"output", "dpi = 300"}}},
      {"annotate.orientation.units", {{"output", "dpi = 300"}}},
      {"glyphs.subsample.method=\"random\"", {{"glyphs.subsample", "count = 10"}}},
      {"glyphs.subsample.method=\"uniform\"", {{"glyphs.subsample", "fraction = 0.5"}}},
      {"glyphs.auto_range", {{"data", "source = \"npy\""}, {"data", "file = \"v.npy\""}}},
      {"data.preset=\"none\"", {{"data", "vectors = \"/v\""}}},
      {"data.first", {{"data", "file = \"v.npy\""}}},
      {"data.stride", {{"data", "file = \"v.npy\""}}},
      {"data.count", {{"data", "file = \"v.npy\""}}},
      {"context.plane.kind=\"map\"", {{"context.plane", "image = \"map.png\""}}},
      {"context.plane.kind=\"fault\"",
       {{"context.plane.data", "source = \"npy\""},
        {"context.plane.data", "file = \"f.npy\""},
        {"context.plane.data", "components = 1"}}},
  };
  const auto it = kNeeds.find(fullKey);
  return it == kNeeds.end() ? std::vector<std::pair<std::string, std::string>>{} : it->second;
}

// The dotted key of a row as `needs` and the special samples name it (data sources: "data.x").
std::string keyOf(const Place& place, const Key& k) {
  return place.table.empty() ? std::string(k.name) : place.table + "." + std::string(k.name);
}

// Whether a context line sets the key a walk is setting (the walk's own line wins).
bool setsKey(const std::string& line, std::string_view key) {
  return line.starts_with(std::string(key) + " =");
}

template <class S>
void walk(const Section<S>& section, const Place& place, std::function<S&(Scene&)> of) {
  for (const Field<S>& f : section.fields) {
    if (!f.hasMember()) continue;
    const std::string key = keyOf(place, f.key);
    S defaults{};
    for (const std::string& value : samplesFor(key, f.key, f.of(defaults))) {
      Document doc;
      doc.arrayTable = place.array ? place.table : "";
      for (const auto& [table, line] : place.context)
        if (table != place.table || !setsKey(line, f.key.name)) doc.add(table, line);
      for (const std::string& need : {key, key + "=" + value})
        for (const auto& [table, line] : needs(need)) doc.add(table, line);
      doc.add(place.table, std::string(f.key.name) + " = " + value);
      const std::string text = doc.text();
      SCOPED_TRACE(text);
      Scene scene;
      try {
        scene = parseScene(text, "walk.toml");
      } catch (const SceneError& e) {
        ADD_FAILURE() << key << " = " << value << " was refused: " << e.what();
        continue;
      }
      // The member holds what was set: its text as the file spells it is the text given.
      EXPECT_EQ(valueText(f.key, f.of(of(scene))), std::optional<std::string>(value)) << key;
      // toToml writes the whole scene; reading it gives the same scene, member for member.
      Scene written = parseScene(toToml(scene), "written.toml");
      written.sourceText = scene.sourceText;
      EXPECT_TRUE(written == scene) << key << " = " << value << " did not survive toToml";
      EXPECT_EQ(valueText(f.key, f.of(of(written))), std::optional<std::string>(value)) << key;
    }
  }
}

// The names a section's unknown-key message lists, without the [tables].
std::set<std::string> listedKeys(const Place& place) {
  Document doc;
  doc.arrayTable = place.array ? place.table : "";
  for (const auto& [table, line] : place.context) doc.add(table, line);
  doc.add(place.table, "zz_not_a_key = 1");
  std::string message;
  try {
    parseScene(doc.text(), "unknown.toml");
  } catch (const SceneError& e) {
    message = e.what();
  }
  const std::size_t at = message.find("takes: ");
  EXPECT_NE(at, std::string::npos) << message;
  std::set<std::string> names;
  std::string rest = message.substr(at + 7);
  for (std::size_t start = 0; start <= rest.size();) {
    const std::size_t comma = rest.find(", ", start);
    const std::string name = rest.substr(start, comma - start);
    if (!name.starts_with("[")) names.insert(name);
    if (comma == std::string::npos) break;
    start = comma + 2;
  }
  return names;
}

template <class... S>
std::set<std::string> rowNames(const Section<S>&... sections) {
  std::set<std::string> names;
  const auto add = [&](const auto& section) {
    for (const auto& f : section.fields)
      if (f.key.typeName != "table") names.insert(std::string(f.key.name));
  };
  (add(sections), ...);
  return names;
}

const Place kTop{""};
const Place kOutput{"output"};
const Place kCamera{"camera"};
const Place kQuake{"data", false, {{"data", "source = \"quake\""}}};
const Place kSeries{"data", false, {{"data", "source = \"npy\""}}};
const Place kBasin{"data.basin", false, {{"data", "source = \"quake\""}}};
const Place kRaw{
    "data",
    false,
    {{"data", "source = \"raw\""}, {"data", "file = \"v.bin\""}, {"data", "dims = [2, 2, 2]"}}};
const Place kNpy{"data", false, {{"data", "source = \"npy\""}, {"data", "file = \"v.npy\""}}};
const Place kVtk{"data", false, {{"data", "source = \"vtk\""}, {"data", "file = \"v.vtk\""}}};
const Place kTable{"data", false, {{"data", "source = \"table\""}, {"data", "file = \"t.csv\""}}};
const Place kHdf5{
    "data",
    false,
    {{"data", "source = \"hdf5\""}, {"data", "file = \"v.h5\""}, {"data", "preset = \"gadget\""}}};
const Place kXdmf{"data", false, {{"data", "source = \"xdmf\""}, {"data", "file = \"v.xmf\""}}};
const Place kMemory{"data", false, {{"data", "source = \"memory\""}}};
const Place kKeyframe{"camera.keyframe",
                      true,
                      {{"camera.keyframe", "time = 0"},
                       {"camera.keyframe", "position = [1, 0, 0]"},
                       {"camera.keyframe", "look_at = [0, 0, 0]"}}};
const Place kIsosurface{"context.isosurface", true, {{"context.isosurface", "value = 1"}}};
// A leader needs a point; a scale bar under the default perspective camera needs one too.
const Place kText{"annotate.text",
                  true,
                  {{"annotate.text", "text = \"t\""}, {"annotate.text", "at = [0, 0, 0]"}}};
const Place kScalebar{
    "annotate.scalebar",
    true,
    {{"annotate.scalebar", "length = 1"}, {"annotate.scalebar", "at = [0, 0, 0]"}}};

TEST(SceneSchema, EveryRowAndEnumValueRoundTrips) {
  walk(topLevelSchema(), kTop, std::function<Scene&(Scene&)>([](Scene& s) -> Scene& { return s; }));
  walk(outputSchema(), kOutput,
       std::function([](Scene& s) -> OutputSettings& { return s.output; }));
  walk(cameraSchema(), kCamera,
       std::function([](Scene& s) -> CameraSettings& { return s.camera; }));
  walk(dataSchema(), Place{"data"},
       std::function([](Scene& s) -> DataSettings& { return s.data; }));
  walk(fileSeriesSchema(), kSeries,
       std::function([](Scene& s) -> FileSeriesSettings& { return s.data.npy.file; }));
  walk(quakeSchema(), kQuake,
       std::function([](Scene& s) -> QuakeSettings& { return s.data.quake; }));
  walk(basinSchema(), kBasin,
       std::function([](Scene& s) -> BasinSettings& { return s.data.quake.basin; }));
  walk(rawSchema(), kRaw, std::function([](Scene& s) -> RawSettings& { return s.data.raw; }));
  walk(npySchema(), kNpy, std::function([](Scene& s) -> NpySettings& { return s.data.npy; }));
  walk(vtkSchema(), kVtk, std::function([](Scene& s) -> VtkSettings& { return s.data.vtk; }));
  walk(tableSchema(), kTable,
       std::function([](Scene& s) -> TableSettings& { return s.data.table; }));
  walk(hdf5Schema(), kHdf5, std::function([](Scene& s) -> Hdf5Settings& { return s.data.hdf5; }));
  walk(xdmfSchema(), kXdmf, std::function([](Scene& s) -> XdmfSettings& { return s.data.xdmf; }));
  walk(memorySchema(), kMemory,
       std::function([](Scene& s) -> MemorySettings& { return s.data.memory; }));
  walk(filterSchema(), Place{"filters"},
       std::function([](Scene& s) -> FilterSettings& { return s.filters; }));
  walk(glyphSchema(), Place{"glyphs"},
       std::function([](Scene& s) -> GlyphSettings& { return s.glyphs; }));
  walk(historySchema(), Place{"glyphs.history"},
       std::function([](Scene& s) -> LinearHistoryParams& { return s.glyphs.history; }));
  walk(orientationDifferenceSchema(), Place{"glyphs.orientation_difference"},
       std::function([](Scene& s) -> OrientationDifferenceParams& {
         return s.glyphs.orientationDifference;
       }));
  walk(dipoleSchema(), Place{"glyphs.dipole"},
       std::function([](Scene& s) -> DipoleSettings& { return s.glyphs.dipole; }));
  walk(cometSchema(), Place{"glyphs.comet"},
       std::function([](Scene& s) -> CometSettings& { return s.glyphs.comet; }));
  walk(triglyphSchema(), Place{"glyphs.triglyph"},
       std::function([](Scene& s) -> TriglyphSettings& { return s.glyphs.triglyph; }));
  walk(twigSchema(), Place{"glyphs.twig"},
       std::function([](Scene& s) -> TwigSettings& { return s.glyphs.twig; }));
  walk(haloSchema(), Place{"glyphs.halo"},
       std::function([](Scene& s) -> HaloSettings& { return s.glyphs.halo; }));
  walk(subsampleSchema(), Place{"glyphs.subsample"},
       std::function([](Scene& s) -> SubsampleSettings& { return s.glyphs.subsample; }));
  walk(crossSchema(), Place{"glyphs.cross"},
       std::function([](Scene& s) -> CrossSettings& { return s.glyphs.cross; }));
  walk(ringSchema(), Place{"glyphs.rings"},
       std::function([](Scene& s) -> RingSettings& { return s.glyphs.rings; }));
  walk(arrowSchema(), Place{"glyphs.arrow"},
       std::function([](Scene& s) -> ArrowSettings& { return s.glyphs.arrow; }));
  walk(isosurfaceSchema(), kIsosurface,
       std::function([](Scene& s) -> IsosurfaceSettings& { return s.context.isosurfaces.at(0); }));
  walk(latticeSchema(), Place{"context.lattice", true},
       std::function([](Scene& s) -> LatticeSettings& { return s.context.lattices.at(0); }));
  walk(sliceSchema(), Place{"context.slice", true},
       std::function([](Scene& s) -> SliceSettings& { return s.context.slices.at(0); }));
  walk(planeSchema(), Place{"context.plane", true},
       std::function([](Scene& s) -> PlaneSettings& { return s.context.planes.at(0); }));
  walk(boxSchema(), Place{"context.box"},
       std::function([](Scene& s) -> BoxSettings& { return s.context.box; }));
  walk(axesSchema(), Place{"context.axes"},
       std::function([](Scene& s) -> AxesSettings& { return s.context.axes; }));
  walk(colorbarSchema(), Place{"colorbar"},
       std::function([](Scene& s) -> ColorbarSettings& { return s.colorbar; }));
  walk(textLabelSchema(), kText,
       std::function([](Scene& s) -> TextLabelSettings& { return s.annotate.texts.front(); }));
  walk(scalebarSchema(), kScalebar,
       std::function([](Scene& s) -> ScalebarSettings& { return s.annotate.scalebars.front(); }));
  walk(orientationSchema(), Place{"annotate.orientation"},
       std::function([](Scene& s) -> OrientationSettings& { return s.annotate.orientation; }));
  walk(lightingSchema(), Place{"lighting"},
       std::function([](Scene& s) -> LightingSettings& { return s.lighting; }));
  walk(aoSchema(), Place{"lighting.ao"},
       std::function([](Scene& s) -> AmbientOcclusionSettings& { return s.lighting.ao; }));
  walk(lightSchema(), Place{"lighting.light"},
       std::function([](Scene& s) -> DirectionalLightSettings& { return s.lighting.light; }));
  walk(depthCueSchema("lighting.fog"), Place{"lighting.fog"},
       std::function([](Scene& s) -> DepthCueSettings& { return s.lighting.fog; }));
  walk(depthCueSchema("lighting.attenuation"), Place{"lighting.attenuation"},
       std::function([](Scene& s) -> DepthCueSettings& { return s.lighting.attenuation; }));
  walk(ssaoSchema(), Place{"preview.ssao"},
       std::function([](Scene& s) -> SsaoSettings& { return s.preview.ssao; }));
  walk(videoSchema(), Place{"output.video"},
       std::function([](Scene& s) -> VideoSettings& { return s.output.video; }));
  walk(keyframeSchema(), kKeyframe,
       std::function([](Scene& s) -> CameraKeyframe& { return s.camera.keyframes.at(0); }));
  walk(orbitSchema(), Place{"camera.orbit"},
       std::function([](Scene& s) -> CameraOrbit& { return s.camera.orbit; }));
  walk(animationSchema(), Place{"animation"},
       std::function([](Scene& s) -> AnimationSettings& { return s.animation; }));
}

// The parser accepts exactly the table's keys: each unknown-key message lists them.
TEST(SceneSchema, EachSectionTakesExactlyItsRows) {
  EXPECT_EQ(listedKeys(kTop), rowNames(topLevelSchema()));
  EXPECT_EQ(listedKeys(kOutput), rowNames(outputSchema()));
  EXPECT_EQ(listedKeys(kCamera), rowNames(cameraSchema()));
  EXPECT_EQ(listedKeys(kQuake), rowNames(dataSchema(), quakeSchema()));
  EXPECT_EQ(listedKeys(kBasin), rowNames(basinSchema()));
  EXPECT_EQ(listedKeys(kRaw), rowNames(dataSchema(), rawSchema(), fileSeriesSchema()));
  EXPECT_EQ(listedKeys(kNpy), rowNames(dataSchema(), npySchema(), fileSeriesSchema()));
  EXPECT_EQ(listedKeys(kVtk), rowNames(dataSchema(), vtkSchema(), fileSeriesSchema()));
  EXPECT_EQ(listedKeys(kTable), rowNames(dataSchema(), tableSchema(), fileSeriesSchema()));
  EXPECT_EQ(listedKeys(kHdf5), rowNames(dataSchema(), hdf5Schema(), fileSeriesSchema()));
  EXPECT_EQ(listedKeys(kXdmf), rowNames(dataSchema(), xdmfSchema(), fileSeriesSchema()));
  EXPECT_EQ(listedKeys(kMemory), rowNames(dataSchema(), memorySchema()));
  EXPECT_EQ(listedKeys(Place{"filters"}), rowNames(filterSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs"}), rowNames(glyphSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.history"}), rowNames(historySchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.orientation_difference"}),
            rowNames(orientationDifferenceSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.dipole"}), rowNames(dipoleSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.comet"}), rowNames(cometSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.triglyph"}), rowNames(triglyphSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.twig"}), rowNames(twigSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.halo"}), rowNames(haloSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.subsample"}), rowNames(subsampleSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.cross"}), rowNames(crossSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.rings"}), rowNames(ringSchema()));
  EXPECT_EQ(listedKeys(Place{"glyphs.arrow"}), rowNames(arrowSchema()));
  EXPECT_EQ(listedKeys(kIsosurface), rowNames(isosurfaceSchema()));
  EXPECT_EQ(listedKeys(Place{"context.lattice", true}), rowNames(latticeSchema()));
  EXPECT_EQ(listedKeys(Place{"context.slice", true}), rowNames(sliceSchema()));
  EXPECT_EQ(listedKeys(Place{"context.plane", true}), rowNames(planeSchema()));
  EXPECT_EQ(listedKeys(Place{"context.box"}), rowNames(boxSchema()));
  EXPECT_EQ(listedKeys(Place{"context.axes"}), rowNames(axesSchema()));
  EXPECT_EQ(listedKeys(Place{"colorbar"}), rowNames(colorbarSchema()));
  EXPECT_EQ(listedKeys(kText), rowNames(textLabelSchema()));
  EXPECT_EQ(listedKeys(kScalebar), rowNames(scalebarSchema()));
  EXPECT_EQ(listedKeys(Place{"annotate.orientation"}), rowNames(orientationSchema()));
  EXPECT_EQ(listedKeys(Place{"lighting"}), rowNames(lightingSchema()));
  EXPECT_EQ(listedKeys(Place{"lighting.ao"}), rowNames(aoSchema()));
  EXPECT_EQ(listedKeys(Place{"lighting.light"}), rowNames(lightSchema()));
  EXPECT_EQ(listedKeys(Place{"lighting.fog"}), rowNames(depthCueSchema("lighting.fog")));
  EXPECT_EQ(listedKeys(Place{"lighting.attenuation"}),
            rowNames(depthCueSchema("lighting.attenuation")));
  EXPECT_EQ(listedKeys(Place{"preview.ssao"}), rowNames(ssaoSchema()));
  EXPECT_EQ(listedKeys(Place{"output.video"}), rowNames(videoSchema()));
  EXPECT_EQ(listedKeys(kKeyframe), rowNames(keyframeSchema()));
  EXPECT_EQ(listedKeys(Place{"camera.orbit"}), rowNames(orbitSchema()));
  EXPECT_EQ(listedKeys(Place{"animation"}), rowNames(animationSchema()));
}

// Every section is documented, and each documented enum lists exactly its names.
TEST(SceneSchema, DocsCoverEverySectionAndEnum) {
  std::set<std::string> ids;
  for (const SectionDoc& section : schemaDocs()) {
    EXPECT_TRUE(ids.insert(section.id).second) << "two sections named " << section.id;
    for (const KeyDoc& key : section.keys) {
      EXPECT_FALSE(key.doc.empty()) << section.id << "." << key.name << " has no meaning";
      EXPECT_FALSE(key.type.empty()) << section.id << "." << key.name;
      for (const std::string& choice : key.choices)
        EXPECT_NE(key.allowedText.find("\"" + choice + "\""), std::string::npos)
            << section.id << "." << key.name << " does not list " << choice;
    }
  }
  // A marker that names no section is reported, and a table is regenerated from the schema.
  std::vector<std::string> unknown;
  const std::string text = regenerateKeyTables(
      "a\n<!-- keys: glyphs.arrow -->\nstale\n<!-- /keys -->\n<!-- keys: nope -->\nx\n<!-- /keys "
      "-->",
      unknown);
  EXPECT_EQ(unknown, std::vector<std::string>{"nope"});
  EXPECT_NE(text.find("| `shaft_ratio` | number | `0.12` | `(0, 1]` |"), std::string::npos) << text;
  EXPECT_EQ(text.find("stale"), std::string::npos);
}

}  // namespace
}  // namespace gt::scene
