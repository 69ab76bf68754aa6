// The colour legend in the render: annotate/colorbar.h lays it out and draws it (and writes the
// SVG); this composites its raster into the film.
//
// The film holds linear, premultiplied RGBA (tracer/film.h), which writeImage then encodes; the
// legend's raster is in that same space and goes "over" the colour of the pixels it covers,
// before the image is written: drawColorbar does it for an ImageFilm, ColorbarSink for tiles on
// their way to any other sink (the streaming writers of wall-size prints). The AOVs (depth,
// normal, AO, id) keep the scene's values: the legend is an overlay, not part of the scene.
//
//   const annotate::ColorbarRaster legend = annotate::rasterizeColorbar(spec, colormap, ...);
//   ColorbarSink sink(film, legend);   // or, after rendering: drawColorbar(film, spec, ...)
//   renderer.render(sink);
#pragma once

#include <string>
#include <vector>

#include "annotate/colorbar.h"
#include "materials/colormap.h"
#include "tracer/film.h"

namespace gt::tracer {

// "Over" the raster onto the part of `tile` it covers; pixels outside it stay bit-identical.
void compositeColorbar(const annotate::ColorbarRaster& raster, TileBuffer& tile);

// Rasterises and composites into a finished film; does nothing when !spec.enabled. Returns the
// raster's warnings.
std::vector<std::string> drawColorbar(ImageFilm& film, const annotate::ColorbarSpec& spec,
                                      const materials::Colormap& colormap, double lo, double hi);

// Composites the legend into each tile on its way to `next`; tiles that miss the legend pass
// through untouched. Thread-safe as TileSink requires (the raster is only read); the raster and
// `next` must outlive the sink.
class ColorbarSink final : public TileSink {
 public:
  ColorbarSink(TileSink& next, const annotate::ColorbarRaster& raster)
      : next_(next), raster_(raster) {}
  void consume(const TileBuffer& tile) override;

 private:
  TileSink& next_;
  const annotate::ColorbarRaster& raster_;
};

// "Over" an overlay's raster (annotate/overlay.h) onto the part of `tile` it covers, as
// compositeColorbar does.
void compositeOverlay(const annotate::OverlayRaster& raster, TileBuffer& tile);

// Composites each raster, in order, into the tiles on their way to `next`; as ColorbarSink.
class OverlaySink final : public TileSink {
 public:
  OverlaySink(TileSink& next, const std::vector<annotate::OverlayRaster>& rasters)
      : next_(next), rasters_(rasters) {}
  void consume(const TileBuffer& tile) override;

 private:
  TileSink& next_;
  const std::vector<annotate::OverlayRaster>& rasters_;
};

}  // namespace gt::tracer
