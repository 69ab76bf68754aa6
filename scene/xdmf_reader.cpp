// XDMF light data with pugixml, heavy data through scene/hdf5_file.h (scene/xdmf_reader.h).
// Opening parses every file of the series and checks each timestep's grid: its topology and
// geometry types, and that the attributes asked for exist with one centre. read(k) then reads
// that timestep's heavy data alone.
#include "scene/xdmf_reader.h"

#include <pugixml.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "scene/file_series.h"
#include "scene/hdf5_file.h"

namespace gt::scene {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kAxes = 3;
// Dimensions beyond this rank are no mesh data glyphtrace draws; the bound keeps a garbage
// attribute from allocating.
constexpr std::size_t kMaxRank = 8;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(std::string_view s) {
  const auto isSpace = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return std::string(s);
}

// The first of `names` that the element has (XDMF 2 and 3 spell some attributes differently).
std::string attr(const pugi::xml_node& node, std::initializer_list<const char*> names) {
  for (const char* name : names)
    if (const pugi::xml_attribute a = node.attribute(name)) return a.value();
  return "";
}

enum class Topology { CoRect, Rect, Polyvertex, Tetrahedron, Hexahedron };
enum class Centre { Node, Cell };

// One parsed .xmf file.
struct XmfFile {
  fs::path path;
  std::string text;  // for line:column of offsets
  std::unique_ptr<pugi::xml_document> doc;
  std::vector<pugi::xml_node> steps;  // the Uniform grids, in time order
  std::vector<double> times;          // empty: the file records none
};

class XdmfReader final : public FieldReader {
 public:
  explicit XdmfReader(const XdmfSettings& settings);
  std::size_t timestepCount() const override { return count_; }
  FieldFrame read(std::size_t timestep) const override;
  std::vector<double> recordedTimes() const override { return times_; }

 private:
  XmfFile parse(const fs::path& path) const;
  // The vector's attributes in the step's grid: one (n × 3) or three (n each), and the scalars'.
  struct Selection {
    std::vector<pugi::xml_node> vectors;
    std::vector<pugi::xml_node> scalars;
    Centre centre = Centre::Node;
  };
  Selection select(const XmfFile& file, const pugi::xml_node& grid) const;

  XdmfSettings settings_;
  FileSeries series_;
  std::vector<XmfFile> files_;
  std::size_t perFile_ = 1;
  std::size_t count_ = 0;
  std::vector<double> times_;
};

// "file:line:column" of a byte offset into the file's text.
std::string position(const XmfFile& f, std::ptrdiff_t offset) {
  std::size_t line = 1, column = 1;
  const auto end = std::min<std::size_t>(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(offset, 0)), f.text.size());
  for (std::size_t i = 0; i < end; ++i) {
    if (f.text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return f.path.string() + ":" + std::to_string(line) + ":" + std::to_string(column);
}

[[noreturn]] void fail(const XmfFile& f, const pugi::xml_node& node, const std::string& what) {
  // pugixml's offset is the element's name; the '<' before it is where an editor shows it.
  std::ptrdiff_t at = node.offset_debug();
  if (at > 0 && static_cast<std::size_t>(at) <= f.text.size() &&
      f.text[static_cast<std::size_t>(at) - 1] == '<')
    --at;
  throw DataError(position(f, at) + ": <" + node.name() + ">: " + what);
}

std::vector<std::uint64_t> dimensions(const XmfFile& f, const pugi::xml_node& item) {
  const std::string text = attr(item, {"Dimensions"});
  std::vector<std::uint64_t> dims;
  std::istringstream in(text);
  for (std::string word; in >> word;) {
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(word.c_str(), &end, 10);
    if (*end != '\0' || errno != 0 || word.front() == '-')
      fail(f, item, "Dimensions=\"" + text + "\" is not a list of whole numbers");
    dims.push_back(v);
  }
  if (dims.empty() || dims.size() > kMaxRank)
    fail(f, item,
         "Dimensions=\"" + text + "\"; expected 1 to " + std::to_string(kMaxRank) +
             " whole numbers, the slowest axis first");
  return dims;
}

std::uint64_t product(const std::vector<std::uint64_t>& dims) {
  std::uint64_t n = 1;
  for (const std::uint64_t d : dims) {
    if (d != 0 && n > UINT64_MAX / d) return UINT64_MAX;
    n *= d;
  }
  return n;
}

// The numbers of an inline (Format="XML") item, as doubles.
std::vector<double> inlineNumbers(const XmfFile& f, const pugi::xml_node& item,
                                  std::uint64_t expected) {
  const std::string text = item.text().get();
  std::vector<double> out;
  const char* p = text.c_str();
  while (true) {
    while (*p != '\0' && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) {
      std::string word;
      for (const char* q = p; *q != '\0' && !std::isspace(static_cast<unsigned char>(*q)); ++q)
        word += *q;
      fail(f, item,
           "inline data holds \"" + word + "\" after " + std::to_string(out.size()) +
               " numbers; expected numbers only");
    }
    out.push_back(v);
    if (out.size() > expected) break;
    p = end;
  }
  if (out.size() != expected)
    fail(f, item,
         "inline data holds " + std::string(out.size() > expected ? "more than " : "") +
             std::to_string(out.size()) + " numbers; Dimensions=\"" + attr(item, {"Dimensions"}) +
             "\" says " + std::to_string(expected));
  return out;
}

// Where an HDF item's data lies: "file.h5:/path", the file relative to the .xmf.
std::pair<fs::path, std::string> heavyPath(const XmfFile& f, const pugi::xml_node& item) {
  const std::string text = trim(item.text().get());
  const std::size_t colon = text.rfind(":/");
  if (colon == std::string::npos || colon == 0)
    fail(f, item, "HDF data \"" + text + "\"; expected \"file.h5:/path/to/dataset\"");
  fs::path file = text.substr(0, colon);
  if (file.is_relative()) file = f.path.parent_path() / file;
  return {file.lexically_normal(), text.substr(colon + 1)};
}

// One data item's values as T (float for fields and coordinates, int64 for connectivity), in C
// order, with its dimensions.
template <class T>
std::vector<T> readItem(const XmfFile& f, const pugi::xml_node& item,
                        std::vector<std::uint64_t>& dims) {
  if (item.attribute("Reference"))
    fail(f, item, "Reference items are not supported; give the data item itself");
  const std::string itemType = lower(attr(item, {"ItemType"}));
  dims = dimensions(f, item);
  const std::uint64_t n = product(dims);
  if (n == UINT64_MAX || n > (std::uint64_t{1} << 40))
    fail(f, item, "Dimensions=\"" + attr(item, {"Dimensions"}) + "\" is too large");
  // `out` is allocated only once the data is known to hold n values: the numbers of an inline
  // item counted, an HDF5 dataset's shape checked (fuzz_xdmf: Dimensions="1263574748" over
  // three numbers ran out of memory).
  if (itemType.empty() || itemType == "uniform") {
    const std::string format = lower(attr(item, {"Format"}));
    if (format.empty() || format == "xml") {
      const std::vector<double> v = inlineNumbers(f, item, n);
      std::vector<T> out(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<T>(v[i]);
      return out;
    }
    if (format != "hdf")
      fail(f, item,
           "Format=\"" + attr(item, {"Format"}) + "\" is not supported; allowed: XML, HDF");
    const auto [file, dataset] = heavyPath(f, item);
    const h5::File h5(file);
    const std::vector<std::uint64_t> shape = h5.shape(dataset);
    if (product(shape) != n)
      fail(f, item,
           "Dimensions=\"" + attr(item, {"Dimensions"}) + "\", but " + h5.name() + ":" + dataset +
               " has shape " + h5::shapeText(shape));
    std::vector<T> out(static_cast<std::size_t>(n));
    const std::vector<std::uint64_t> start(shape.size(), 0);
    if constexpr (std::is_same_v<T, float>)
      h5.readFloats(dataset, start, shape, {}, out.data());
    else
      h5.readIndices(dataset, start, shape, {}, out.data());
    return out;
  }
  if (itemType != "hyperslab")
    fail(f, item,
         "ItemType=\"" + attr(item, {"ItemType"}) +
             "\" is not supported; allowed: Uniform, HyperSlab");
  // A HyperSlab: the selection (start, stride and count per axis of the source), then the source.
  const pugi::xml_node selection = item.child("DataItem");
  const pugi::xml_node source = selection.next_sibling("DataItem");
  if (!selection || !source)
    fail(f, item, "a HyperSlab holds two DataItems: the selection (3 × rank numbers) and the data");
  const std::vector<std::uint64_t> sourceDims = dimensions(f, source);
  const std::size_t rank = sourceDims.size();
  const std::vector<double> sel = inlineNumbers(f, selection, 3 * rank);
  std::vector<std::uint64_t> start(rank), stride(rank), count(rank);
  for (std::size_t a = 0; a < rank; ++a) {
    for (const double v : {sel[a], sel[rank + a], sel[2 * rank + a]})
      if (!(v >= 0) || v != std::floor(v))
        fail(
            f, selection,
            "the HyperSlab selection holds " + std::to_string(v) + "; expected whole numbers >= 0");
    start[a] = static_cast<std::uint64_t>(sel[a]);
    stride[a] = static_cast<std::uint64_t>(sel[rank + a]);
    count[a] = static_cast<std::uint64_t>(sel[2 * rank + a]);
    if (count[a] == 0 || stride[a] == 0 || start[a] + (count[a] - 1) * stride[a] >= sourceDims[a])
      fail(f, selection,
           "the HyperSlab selection runs past axis " + std::to_string(a) +
               " of the data's Dimensions=\"" + attr(source, {"Dimensions"}) + "\"");
  }
  if (product(count) != n)
    fail(f, item,
         "Dimensions=\"" + attr(item, {"Dimensions"}) + "\", but the selection picks " +
             std::to_string(product(count)) + " values");
  if (lower(attr(source, {"Format"})) == "hdf") {
    const auto [file, dataset] = heavyPath(f, source);
    const h5::File h5(file);
    const std::vector<std::uint64_t> shape = h5.shape(dataset);
    if (shape != sourceDims)
      fail(f, source,
           "Dimensions=\"" + attr(source, {"Dimensions"}) + "\", but " + h5.name() + ":" + dataset +
               " has shape " + h5::shapeText(shape));
    std::vector<T> out(static_cast<std::size_t>(n));
    if constexpr (std::is_same_v<T, float>)
      h5.readFloats(dataset, start, count, stride, out.data());
    else
      h5.readIndices(dataset, start, count, stride, out.data());
    return out;
  }
  std::vector<std::uint64_t> whole;
  const std::vector<T> all = readItem<T>(f, source, whole);
  std::vector<T> out(static_cast<std::size_t>(n));  // the selection lies inside `all`
  // Walk the selection in C order.
  std::vector<std::uint64_t> index(rank, 0);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint64_t linear = 0;
    for (std::size_t a = 0; a < rank; ++a)
      linear = linear * whole[a] + start[a] + index[a] * stride[a];
    out[i] = all[static_cast<std::size_t>(linear)];
    for (std::size_t a = rank; a-- > 0;) {
      if (++index[a] < count[a]) break;
      index[a] = 0;
    }
  }
  return out;
}

std::vector<pugi::xml_node> dataItems(const pugi::xml_node& node) {
  std::vector<pugi::xml_node> items;
  for (const pugi::xml_node& item : node.children("DataItem")) items.push_back(item);
  return items;
}

Topology topologyOf(const XmfFile& f, const pugi::xml_node& grid) {
  const pugi::xml_node topo = grid.child("Topology");
  if (!topo) fail(f, grid, "the grid has no <Topology>");
  const std::string type = lower(attr(topo, {"TopologyType", "Type"}));
  if (type == "3dcorectmesh") return Topology::CoRect;
  if (type == "3drectmesh") return Topology::Rect;
  if (type == "polyvertex") return Topology::Polyvertex;
  if (type == "tetrahedron") return Topology::Tetrahedron;
  if (type == "hexahedron") return Topology::Hexahedron;
  fail(f, topo,
       "TopologyType \"" + attr(topo, {"TopologyType", "Type"}) +
           "\" is not supported; allowed: 3DCoRectMesh, 3DRectMesh, Polyvertex, "
           "Tetrahedron, Hexahedron");
}

std::string geometryType(const XmfFile& f, const pugi::xml_node& grid, Topology topology) {
  const pugi::xml_node geo = grid.child("Geometry");
  if (!geo) fail(f, grid, "the grid has no <Geometry>");
  const std::string type = lower(attr(geo, {"GeometryType", "Type"}));
  const bool ok = topology == Topology::CoRect ? type == "origin_dxdydz"
                  : topology == Topology::Rect ? type == "vxvyvz"
                                               : type == "xyz" || type == "x_y_z";
  if (!ok)
    fail(f, geo,
         "GeometryType \"" + attr(geo, {"GeometryType", "Type"}) +
             "\" with this topology; allowed: " +
             (topology == Topology::CoRect ? "ORIGIN_DXDYDZ"
              : topology == Topology::Rect ? "VXVYVZ"
                                           : "XYZ or X_Y_Z"));
  const std::size_t items = dataItems(geo).size();
  const std::size_t expected = type == "origin_dxdydz" ? 2 : type == "xyz" ? 1 : 3;
  if (items != expected)
    fail(f, geo,
         "GeometryType " + attr(geo, {"GeometryType", "Type"}) + " takes " +
             std::to_string(expected) + " DataItem(s); found " + std::to_string(items));
  return type;
}

// The node counts nz, ny, nx of a structured topology.
std::vector<std::uint64_t> structuredDims(const XmfFile& f, const pugi::xml_node& grid) {
  const pugi::xml_node topo = grid.child("Topology");
  const std::string text = attr(topo, {"Dimensions", "NumberOfElements"});
  std::vector<std::uint64_t> dims;
  std::istringstream in(text);
  for (std::uint64_t v = 0; in >> v;) dims.push_back(v);
  if (dims.size() != kAxes || !in.eof() ||
      std::ranges::any_of(dims, [](auto d) { return d < 1 || d > INT_MAX; }))
    fail(f, topo,
         "Dimensions=\"" + text + "\"; expected three node counts nz ny nx, each 1 or more");
  return dims;
}

XmfFile XdmfReader::parse(const fs::path& path) const {
  XmfFile f;
  f.path = path;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw DataError(path.string() + ": cannot be read");
    std::ostringstream ss;
    ss << in.rdbuf();
    f.text = ss.str();
  }
  f.doc = std::make_unique<pugi::xml_document>();
  const pugi::xml_parse_result result = f.doc->load_buffer(f.text.data(), f.text.size());
  if (!result)
    throw DataError(position(f, result.offset) + ": XML syntax error: " + result.description());
  const pugi::xml_node root = f.doc->child("Xdmf");
  if (!root)
    throw DataError(path.string() + ": not an XDMF file: the root element is <" +
                    std::string(f.doc->document_element().name()) + ">, expected <Xdmf>");
  const pugi::xml_node domain = root.child("Domain");
  if (!domain) fail(f, root, "no <Domain>");
  const pugi::xml_node top = domain.child("Grid");
  if (!top) fail(f, domain, "no <Grid>");
  const std::string gridType = lower(attr(top, {"GridType"}));
  if (gridType == "collection") {
    if (lower(attr(top, {"CollectionType"})) != "temporal")
      fail(f, top,
           "CollectionType=\"" + attr(top, {"CollectionType"}) +
               "\" is not supported; allowed: Temporal (its grids are the timesteps)");
    for (const pugi::xml_node& g : top.children("Grid")) {
      const std::string t = lower(attr(g, {"GridType"}));
      if (!t.empty() && t != "uniform")
        fail(f, g,
             "a Temporal collection's grids must be Uniform; found GridType=\"" +
                 attr(g, {"GridType"}) + "\"");
      f.steps.push_back(g);
    }
    if (f.steps.empty()) fail(f, top, "the Temporal collection holds no <Grid>");
    // The times: each grid's <Time Value>, or the collection's <Time TimeType="List">.
    std::size_t timed = 0;
    for (const pugi::xml_node& g : f.steps)
      if (const pugi::xml_node t = g.child("Time"); t && t.attribute("Value")) {
        ++timed;
        const std::string v = t.attribute("Value").value();
        char* end = nullptr;
        const double time = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || !std::isfinite(time))
          fail(f, t, "Value=\"" + v + "\" is not a number");
        f.times.push_back(time);
      }
    if (timed != 0 && timed != f.steps.size())
      fail(f, top,
           std::to_string(timed) + " of the collection's " + std::to_string(f.steps.size()) +
               " grids have a <Time Value>; expected every one or none");
    if (const pugi::xml_node t = top.child("Time"); timed == 0 && t) {
      if (lower(attr(t, {"TimeType", "Type"})) != "list")
        fail(f, t, "a collection's <Time> must be TimeType=\"List\" (else give each grid its own)");
      const pugi::xml_node item = t.child("DataItem");
      if (!item) fail(f, t, "the time list has no DataItem");
      const std::vector<double> values = inlineNumbers(f, item, product(dimensions(f, item)));
      if (values.size() != f.steps.size())
        fail(f, item,
             std::to_string(values.size()) + " times for " + std::to_string(f.steps.size()) +
                 " grids");
      f.times = values;
    }
  } else if (gridType.empty() || gridType == "uniform") {
    f.steps.push_back(top);
    if (const pugi::xml_node t = top.child("Time"); t && t.attribute("Value"))
      f.times.push_back(t.attribute("Value").as_double());
  } else {
    fail(f, top,
         "GridType=\"" + attr(top, {"GridType"}) +
             "\" is not supported; allowed: Uniform, or a Temporal Collection");
  }
  for (const pugi::xml_node& g : f.steps) {
    const Topology topology = topologyOf(f, g);
    static_cast<void>(geometryType(f, g, topology));
    if (topology == Topology::CoRect || topology == Topology::Rect) {
      static_cast<void>(structuredDims(f, g));
    } else if (topology != Topology::Polyvertex && !g.child("Topology").child("DataItem")) {
      fail(f, g.child("Topology"), "the cells' connectivity DataItem is missing");
    }
    static_cast<void>(select(f, g));
  }
  return f;
}

XdmfReader::Selection XdmfReader::select(const XmfFile& f, const pugi::xml_node& grid) const {
  std::vector<pugi::xml_node> attributes;
  for (const pugi::xml_node& a : grid.children("Attribute")) attributes.push_back(a);
  const auto names = [&] {
    std::string s;
    for (const pugi::xml_node& a : attributes)
      s += (s.empty() ? "" : ", ") + std::string(a.attribute("Name").value()) + " (" +
           (attr(a, {"AttributeType", "Type"}).empty() ? "Scalar"
                                                       : attr(a, {"AttributeType", "Type"})) +
           ", " + (attr(a, {"Center"}).empty() ? "Node" : attr(a, {"Center"})) + ")";
    return s.empty() ? std::string("none") : s;
  };
  const auto find = [&](const std::string& name) {
    for (const pugi::xml_node& a : attributes)
      if (name == a.attribute("Name").value()) return a;
    fail(f, grid, "no attribute named \"" + name + "\"; the grid has: " + names());
  };
  Selection s;
  if (!settings_.components.empty()) {
    for (const std::string& c : settings_.components) s.vectors.push_back(find(c));
  } else if (!settings_.vectors.empty()) {
    s.vectors.push_back(find(settings_.vectors));
  } else {
    for (const pugi::xml_node& a : attributes)
      if (lower(attr(a, {"AttributeType", "Type"})) == "vector") {
        s.vectors.push_back(a);
        break;
      }
    if (s.vectors.empty())
      fail(f, grid,
           "no Vector attribute; name one with vectors = \"...\", or three scalar ones "
           "with components = [...]; the grid has: " +
               names());
  }
  for (const ScalarSource& scalar : settings_.scalars) s.scalars.push_back(find(scalar.path));
  const auto centreOf = [&](const pugi::xml_node& a) {
    const std::string c = lower(attr(a, {"Center"}));
    if (c.empty() || c == "node") return Centre::Node;
    if (c == "cell") return Centre::Cell;
    fail(f, a, "Center=\"" + attr(a, {"Center"}) + "\" is not supported; allowed: Node, Cell");
  };
  s.centre = centreOf(s.vectors.front());
  for (const auto* list : {&s.vectors, &s.scalars})
    for (const pugi::xml_node& a : *list)
      if (centreOf(a) != s.centre)
        fail(f, a,
             "attribute \"" + std::string(a.attribute("Name").value()) +
                 "\" is centred differently from \"" + s.vectors.front().attribute("Name").value() +
                 "\"; the vectors and scalars must share one centre");
  for (const pugi::xml_node& a : s.vectors)
    if (!a.child("DataItem")) fail(f, a, "the attribute has no DataItem");
  for (const pugi::xml_node& a : s.scalars)
    if (!a.child("DataItem")) fail(f, a, "the attribute has no DataItem");
  return s;
}

XdmfReader::XdmfReader(const XdmfSettings& settings) : settings_(settings), series_(settings.file) {
  if (!settings_.components.empty() && settings_.components.size() != kAxes)
    throw DataError(series_.name() + ": components names " +
                    std::to_string(settings_.components.size()) +
                    " attributes; allowed: three, [x, y, z]");
  if (!settings_.components.empty() && !settings_.vectors.empty())
    throw DataError(series_.name() + ": both vectors and components are given; allowed: one");
  for (std::size_t k = 0; k < series_.count(); ++k) {
    XmfFile f = parse(series_.path(k));
    if (!files_.empty() && f.steps.size() != files_.front().steps.size())
      throw DataError(f.path.string() + ": " + std::to_string(f.steps.size()) + " timesteps, but " +
                      files_.front().path.string() + " has " +
                      std::to_string(files_.front().steps.size()) +
                      "; every file of the series must hold as many");
    if (!files_.empty() && f.times.empty() != files_.front().times.empty())
      throw DataError(f.path.string() + ": records " + (f.times.empty() ? "no" : "its") +
                      " timesteps' times, unlike " + files_.front().path.string());
    files_.push_back(std::move(f));
  }
  perFile_ = files_.front().steps.size();
  count_ = perFile_ * files_.size();
  for (const XmfFile& f : files_) times_.insert(times_.end(), f.times.begin(), f.times.end());
}

FieldFrame XdmfReader::read(std::size_t timestep) const {
  if (timestep >= count_)
    throw DataError(series_.name() + ": timestep " + std::to_string(timestep) +
                    " requested; the data has timesteps 0 to " + std::to_string(count_ - 1));
  const XmfFile& f = files_[timestep / perFile_];
  const pugi::xml_node grid = f.steps[timestep % perFile_];
  const Topology topology = topologyOf(f, grid);
  const std::string geoType = geometryType(f, grid, topology);
  const Selection sel = select(f, grid);
  const pugi::xml_node geo = grid.child("Geometry");
  const std::vector<pugi::xml_node> geoItems = dataItems(geo);
  FieldFrame frame;
  std::vector<std::uint64_t> dims;

  if (topology == Topology::CoRect) {
    const std::vector<std::uint64_t> n = structuredDims(f, grid);
    const std::vector<float> origin = readItem<float>(f, geoItems[0], dims);
    if (origin.size() != kAxes) fail(f, geoItems[0], "the origin must hold 3 numbers, z y x");
    const std::vector<float> spacing = readItem<float>(f, geoItems[1], dims);
    if (spacing.size() != kAxes) fail(f, geoItems[1], "the spacing must hold 3 numbers, dz dy dx");
    GridGeometry g{
        glm::ivec3(static_cast<int>(n[2]), static_cast<int>(n[1]), static_cast<int>(n[0])),
        glm::dvec3(origin[2], origin[1], origin[0]),
        glm::dvec3(spacing[2], spacing[1], spacing[0])};
    if (sel.centre == Centre::Cell) {
      if (std::ranges::any_of(n, [](auto d) { return d < 2; }))
        fail(f, grid.child("Topology"), "cell-centred data needs at least 2 nodes along each axis");
      g.dims -= glm::ivec3(1);
      g.origin += 0.5 * g.spacing;
    }
    frame.grid = g;
  } else if (topology == Topology::Rect) {
    const std::vector<std::uint64_t> n = structuredDims(f, grid);
    std::array<std::vector<float>, kAxes> axis;
    for (std::size_t a = 0; a < kAxes; ++a) {
      axis[a] = readItem<float>(f, geoItems[a], dims);
      if (axis[a].size() != n[kAxes - 1 - a])
        fail(f, geoItems[a],
             std::to_string(axis[a].size()) + " coordinates along " +
                 std::string(1, static_cast<char>('x' + a)) + "; the topology has " +
                 std::to_string(n[kAxes - 1 - a]) + " nodes along it");
      if (sel.centre == Centre::Cell) {
        if (axis[a].size() < 2)
          fail(f, grid.child("Topology"),
               "cell-centred data needs at least 2 nodes along each axis");
        for (std::size_t i = 0; i + 1 < axis[a].size(); ++i)
          axis[a][i] = 0.5f * (axis[a][i] + axis[a][i + 1]);
        axis[a].pop_back();
      }
    }
    for (const float z : axis[2])
      for (const float y : axis[1])
        for (const float x : axis[0]) frame.positions.emplace_back(x, y, z);
  } else {
    std::vector<glm::vec3> points;
    if (geoType == "xyz") {
      const std::vector<float> xyz = readItem<float>(f, geoItems[0], dims);
      if (xyz.size() % kAxes != 0)
        fail(f, geoItems[0], "XYZ geometry must hold 3 numbers per point");
      points.resize(xyz.size() / kAxes);
      for (std::size_t i = 0; i < points.size(); ++i)
        points[i] = glm::vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    } else {
      std::array<std::vector<float>, kAxes> c;
      for (std::size_t a = 0; a < kAxes; ++a) c[a] = readItem<float>(f, geoItems[a], dims);
      if (c[1].size() != c[0].size() || c[2].size() != c[0].size())
        fail(f, geo, "X_Y_Z's three items hold different numbers of points");
      points.resize(c[0].size());
      for (std::size_t i = 0; i < points.size(); ++i)
        points[i] = glm::vec3(c[0][i], c[1][i], c[2][i]);
    }
    if (sel.centre == Centre::Node || topology == Topology::Polyvertex) {
      frame.positions = std::move(points);
    } else {
      const std::size_t corners = topology == Topology::Tetrahedron ? 4 : 8;
      const pugi::xml_node connItem = grid.child("Topology").child("DataItem");
      const std::vector<std::int64_t> conn = readItem<std::int64_t>(f, connItem, dims);
      if (conn.size() % corners != 0)
        fail(f, connItem,
             std::to_string(conn.size()) + " node indices are not " + std::to_string(corners) +
                 " per cell");
      frame.positions.resize(conn.size() / corners);
      for (std::size_t c = 0; c < frame.positions.size(); ++c) {
        glm::dvec3 sum(0.0);
        for (std::size_t k = 0; k < corners; ++k) {
          const std::int64_t node = conn[c * corners + k];
          if (node < 0 || static_cast<std::size_t>(node) >= points.size())
            fail(f, connItem,
                 "cell " + std::to_string(c) + " names node " + std::to_string(node) +
                     "; the geometry has nodes 0 to " + std::to_string(points.size() - 1));
          sum += glm::dvec3(points[static_cast<std::size_t>(node)]);
        }
        frame.positions[c] = glm::vec3(sum / static_cast<double>(corners));
      }
    }
  }

  const std::size_t n = frame.pointCount();
  const std::string centreWord = sel.centre == Centre::Cell ? "cell" : "node";
  frame.values.resize(n * kAxes);
  if (sel.vectors.size() == 1) {
    const pugi::xml_node a = sel.vectors.front();
    const std::vector<float> v = readItem<float>(f, a.child("DataItem"), dims);
    if (v.size() != n * kAxes)
      fail(f, a,
           std::to_string(v.size()) + " values; a vector per " + centreWord + " needs " +
               std::to_string(n) + " × 3");
    frame.values = v;
  } else {
    for (std::size_t c = 0; c < kAxes; ++c) {
      const pugi::xml_node a = sel.vectors[c];
      const std::vector<float> v = readItem<float>(f, a.child("DataItem"), dims);
      if (v.size() != n)
        fail(f, a,
             std::to_string(v.size()) + " values; one per " + centreWord + " needs " +
                 std::to_string(n));
      for (std::size_t i = 0; i < n; ++i) frame.values[kAxes * i + c] = v[i];
    }
  }
  for (std::size_t s = 0; s < sel.scalars.size(); ++s) {
    const pugi::xml_node a = sel.scalars[s];
    std::vector<float> v = readItem<float>(f, a.child("DataItem"), dims);
    if (v.size() != n)
      fail(f, a,
           std::to_string(v.size()) + " values; one per " + centreWord + " needs " +
               std::to_string(n));
    frame.scalars.push_back(NamedScalar{settings_.scalars[s].name, std::move(v)});
  }
  return frame;
}

}  // namespace

std::unique_ptr<FieldReader> openXdmfReader(const XdmfSettings& settings) {
  return std::make_unique<XdmfReader>(settings);
}

}  // namespace gt::scene
