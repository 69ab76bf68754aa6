// The scene file's schema: one declarative table per section, each row a key with its member,
// type, allowed range, default and one-line meaning. It is the one place a key is spelt:
//   - the parser reads every plain row generically and writes it back in toToml();
//   - the preview builds its widgets and combo lists from the rows (preview/key_widgets.h);
//   - docs/scene-format.md's key tables are generated from it (tools/scene_docs.cpp), and a
//     test fails when the doc and the table disagree;
//   - the round-trip test walks every row and every enum value.
// Defaults are the section structs' own member initialisers (scene.h): a row reads them from a
// default-constructed struct, so no default is written twice. Rows marked `custom` need more
// than one value's check (a print size, a file series, a Bézier curve): the parser reads those
// keys by hand beside the table, and the schema test checks that the parser accepts exactly the
// table's keys in every section.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "scene/scene.h"
#include "scene/scene_enums.h"

namespace gt::scene {

// The shortest text that reads back as the same double (17 significant digits at most).
std::string formatNumber(double v);

// ------------------------------------------------------------------------------ ranges

inline constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loOpen = false;
  bool hiOpen = false;

  bool contains(double v) const {
    return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
  }
  bool bounded() const;
  bool twoSided() const;
  std::string describe() const;                       // "(0, 1]", "> 0", "any finite number"
  std::string describeEach(std::size_t count) const;  // "3 numbers, each in [0, 1]"
};

inline constexpr Interval kAnyFinite{};
inline constexpr Interval kPositive{.lo = 0.0, .loOpen = true};
inline constexpr Interval kUnitInterval{.lo = 0.0, .hi = 1.0};
constexpr Interval closed(double lo, double hi) {
  return {.lo = lo, .hi = hi};
}
constexpr Interval openClosed(double lo, double hi) {
  return {.lo = lo, .hi = hi, .loOpen = true};
}
constexpr Interval closedOpen(double lo, double hi) {
  return {.lo = lo, .hi = hi, .hiOpen = true};
}
constexpr Interval openOpen(double lo, double hi) {
  return {.lo = lo, .hi = hi, .loOpen = true, .hiOpen = true};
}
constexpr Interval atLeast(double lo) {
  return {.lo = lo};
}

struct IntRange {
  std::int64_t lo = 0;
  std::int64_t hi = kInt64Max;

  bool contains(std::int64_t v) const { return v >= lo && v <= hi; }
  std::string describe() const;  // "[1, 4096]", ">= 0", "1"
};

// Limits that the parser's cross-key checks share with the rows.
// Pixels per side, for output.width/height and what output.print resolves to. 65536 already
// takes a 40,000 x 30,000 wall print; the product is not bounded here (the film indexes pixels
// with 64 bits), so whether a size fits in memory is the renderer's question, not the file's.
inline constexpr IntRange kImageSize{1, 65536};
// From a fax's 1 dpi up past any printer or scanner (2400-4800 dpi) with room to spare, while a
// slipped digit (300000) is still caught.
inline constexpr Interval kDpiRange = closed(1.0, 10000.0);
inline constexpr IntRange kGridDim{1, 100000};
inline constexpr std::int64_t kMaxGridPoints = std::int64_t{1} << 31;  // indices stay in int32
inline constexpr IntRange kComponentCounts{1, 3};      // 2 is refused by the parser: not a field
inline constexpr std::size_t kMaxContextObjects = 64;  // per kind: a figure, not a scene graph

// ------------------------------------------------------------------------------ values

// An enum member seen as its index into its name list (scene_enums.h: index = value).
struct EnumRef {
  void* object = nullptr;
  const std::vector<std::string_view>* names = nullptr;
  int (*get)(const void*) = nullptr;
  void (*set)(void*, int) = nullptr;

  int index() const { return get(object); }
  void setIndex(int i) const { set(object, i); }
  std::string_view name() const { return (*names)[static_cast<std::size_t>(index())]; }
};

// A reference to one key's member in a section struct: what the parser reads into, toToml
// writes from and a widget edits.
using ValueRef =
    std::variant<bool*, int*, std::int64_t*, std::uint64_t*, double*, std::optional<double>*,
                 std::optional<std::int64_t>*, std::string*, std::optional<std::string>*,
                 std::filesystem::path*, std::optional<std::filesystem::path>*, glm::dvec2*,
                 std::optional<glm::dvec2>*, glm::dvec3*, std::optional<glm::dvec3>*, glm::ivec3*,
                 std::vector<glm::dvec2>*, std::vector<std::string>*, EnumRef>;

// How a key is shown beyond its C++ type.
enum class KeyLook {
  Plain,
  Color,     // an sRGB colour in [0, 1]³: a colour picker
  Quantity,  // a quantity name (glyphs.color_by's names): a text field, checked non-empty
};

// One row: everything about a key except where it lives.
struct Key {
  std::string_view name{};
  Interval range{};               // numbers, and each number of a vector
  IntRange integers{};            // integers, and each of an ivec3
  std::string_view allowed{};     // a string's allowed text, or a condition beyond the range
  std::string_view unsetMeans{};  // what an unset optional (or a hand-read key) defaults to
  KeyLook look = KeyLook::Plain;
  bool enabledWhenPresent = false;  // `enabled` defaults to whether the table is given
  bool required = false;            // no default: the table must give it
  bool increasing = false;          // a vec2 [lo, hi] with lo < hi (`allowed` says so)
  bool readByHand = false;          // more than one value's check: the section's code reads it
  bool writeByHand = false;         // ... and writes it
  std::string_view typeName{};      // rows with no member (a table read by hand): "table"
  std::vector<std::string> (*stringChoices)() = nullptr;  // a string from a fixed list
  std::string_view doc{};  // one line of meaning; docs/scene-format.md shows it
};

template <class S>
struct Field {
  Key key;
  ValueRef (*ref)(S&) = nullptr;  // null for a row with no member of its own

  bool hasMember() const { return ref != nullptr; }
  ValueRef of(S& s) const { return ref(s); }
  // Reading through a const struct: ValueRef has no const twin, and readers never write.
  ValueRef of(const S& s) const { return ref(const_cast<S&>(s)); }
};

// One TOML table of the file, [path] (or [[path]] when `array`).
template <class S>
struct Section {
  std::string_view id{};    // the docs' marker name: the path, or "data:npy" for a data source
  std::string_view path{};  // dotted: "glyphs.arrow"; "" for the top level
  bool array = false;       // [[path]]: one table per object
  std::string_view when{};  // a condition for data-source sections: "source = \"npy\""
  std::vector<Field<S>> fields;

  const Field<S>* find(std::string_view name) const {
    for (const Field<S>& f : fields)
      if (f.key.name == name) return &f;
    return nullptr;
  }
};

// ------------------------------------------------------------------------------ rows

template <class E>
const std::vector<std::string_view>& enumNameList() {
  static const std::vector<std::string_view> list = [] {
    std::vector<std::string_view> out;
    for (const auto& entry : enumNames(E{})) out.push_back(entry.name);
    return out;
  }();
  return list;
}

template <class T>
ValueRef refTo(T& value) {
  if constexpr (std::is_enum_v<T>) {
    return EnumRef{&value, &enumNameList<T>(),
                   [](const void* p) { return static_cast<int>(*static_cast<const T*>(p)); },
                   [](void* p, int i) { *static_cast<T*>(p) = static_cast<T>(i); }};
  } else {
    return &value;
  }
}

namespace detail {
template <class M>
struct OwnerOf;
template <class C, class T>
struct OwnerOf<T C::*> {
  using type = C;
};
template <class C, class T>
struct OwnerOf<T& (*)(C&)> {
  using type = C;
};
}  // namespace detail

// A row for the member (or the nested member an accessor function returns): field<&S::m>(key).
template <auto Member>
Field<typename detail::OwnerOf<decltype(Member)>::type> field(Key key) {
  using S = typename detail::OwnerOf<decltype(Member)>::type;
  return {std::move(key), [](S& s) { return refTo(std::invoke(Member, s)); }};
}

// A row with no member: a table the section's code reads by hand (output.print).
template <class S>
Field<S> handReadTable(Key key) {
  key.readByHand = key.writeByHand = true;
  if (key.typeName.empty()) key.typeName = "table";
  return {std::move(key), nullptr};
}

// A row for an int member whose values have names (a slice's axis "x", "y", "z").
template <auto Member, const auto& Names>
Field<typename detail::OwnerOf<decltype(Member)>::type> namedIntField(Key key) {
  using S = typename detail::OwnerOf<decltype(Member)>::type;
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> out;
    for (const auto& entry : Names) out.push_back(entry.name);
    return out;
  }();
  return {std::move(key), [](S& s) -> ValueRef {
            return EnumRef{&std::invoke(Member, s), &names,
                           [](const void* p) { return *static_cast<const int*>(p); },
                           [](void* p, int i) { *static_cast<int*>(p) = i; }};
          }};
}

// ------------------------------------------------------------------------------ the tables

// Each section's rows, in the order the docs list them (and the parser asks for them).
const Section<Scene>& topLevelSchema();
const Section<OutputSettings>& outputSchema();
const Section<CameraSettings>& cameraSchema();
const Section<DataSettings>& dataSchema();
const Section<FileSeriesSettings>& fileSeriesSchema();
const Section<QuakeSettings>& quakeSchema();
const Section<BasinSettings>& basinSchema();
const Section<RawSettings>& rawSchema();
const Section<NpySettings>& npySchema();
const Section<VtkSettings>& vtkSchema();
const Section<TableSettings>& tableSchema();
const Section<Hdf5Settings>& hdf5Schema();
const Section<XdmfSettings>& xdmfSchema();
const Section<MemorySettings>& memorySchema();
const Section<FilterSettings>& filterSchema();
const Section<GlyphSettings>& glyphSchema();
const Section<LinearHistoryParams>& historySchema();
const Section<OrientationDifferenceParams>& orientationDifferenceSchema();
const Section<DipoleSettings>& dipoleSchema();
const Section<CometSettings>& cometSchema();
const Section<TriglyphSettings>& triglyphSchema();
const Section<TwigSettings>& twigSchema();
const Section<HaloSettings>& haloSchema();
const Section<SubsampleSettings>& subsampleSchema();
const Section<CrossSettings>& crossSchema();
const Section<RingSettings>& ringSchema();
const Section<ArrowSettings>& arrowSchema();
const Section<IsosurfaceSettings>& isosurfaceSchema();
const Section<LatticeSettings>& latticeSchema();
const Section<SliceSettings>& sliceSchema();
const Section<PlaneSettings>& planeSchema();
const Section<BoxSettings>& boxSchema();
const Section<AxesSettings>& axesSchema();
const Section<ColorbarSettings>& colorbarSchema();
const Section<TextLabelSettings>& textLabelSchema();
const Section<ScalebarSettings>& scalebarSchema();
const Section<OrientationSettings>& orientationSchema();
const Section<LightingSettings>& lightingSchema();
const Section<AmbientOcclusionSettings>& aoSchema();
const Section<DirectionalLightSettings>& lightSchema();
const Section<DepthCueSettings>& depthCueSchema(std::string_view path);  // fog, attenuation
const Section<SsaoSettings>& ssaoSchema();
const Section<VideoSettings>& videoSchema();
const Section<CameraKeyframe>& keyframeSchema();
const Section<CameraOrbit>& orbitSchema();
const Section<AnimationSettings>& animationSchema();

// ------------------------------------------------------------------------------ documentation

// A member's value as the scene file spells it ("0.35", "\"sphere\"", "[1, 0, 0]"); nullopt for
// an unset optional or an empty path.
std::optional<std::string> valueText(const Key& key, const ValueRef& ref);

// A row as the docs and tools see it, with the default and allowed values as text.
struct KeyDoc {
  std::string name;
  std::string type;         // "number", "integer", "boolean", "string", "enum", "vec3", ...
  std::string defaultText;  // "`0.12`", or what an unset key means
  std::string allowedText;  // "`(0, 1]`", "`\"box\"`, `\"tent\"`", ...
  std::string doc;
  std::vector<std::string> choices;  // an enum's names, each one
  bool custom = false;
};

struct SectionDoc {
  std::string id;
  std::string path;
  std::string heading;  // "[glyphs.arrow]", "[[context.plane]]", "[data] with source = \"npy\""
  std::vector<KeyDoc> keys;
};

// Every section, in the order of docs/scene-format.md.
const std::vector<SectionDoc>& schemaDocs();

// The markdown table of one section (the rows between its markers in docs/scene-format.md).
std::string markdownTable(const SectionDoc& section);

// Rewrites every generated block of a markdown document (<!-- keys: PATH --> ... <!-- /keys -->)
// from the schema; returns the new text, and the paths of markers naming no section in `unknown`.
std::string regenerateKeyTables(const std::string& markdown, std::vector<std::string>& unknown);

}  // namespace gt::scene
