#include "tools/gallery_command.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "glyphtrace/version.h"
#include "materials/colormap.h"
#include "materials/textures.h"
#include "scene/scene.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/film.h"
#include "tracer/image_output.h"
#include "tracer/integrator.h"
#include "tracer/pixel_filter.h"
#include "tracer/renderer.h"
#include "tracer/sampler.h"

namespace gt::tools {
namespace {

constexpr std::array kShapes{scene::GlyphShape::Sphere,   scene::GlyphShape::Ellipsoid,
                             scene::GlyphShape::Comet,    scene::GlyphShape::Arrow,
                             scene::GlyphShape::Triglyph, scene::GlyphShape::Square,
                             scene::GlyphShape::Twig};
constexpr std::array kTextures{materials::TextureKind::Flat, materials::TextureKind::Diffuse,
                               materials::TextureKind::Dipole, materials::TextureKind::Cross,
                               materials::TextureKind::Rings};
// Each cell shows a 3 × 3 patch of a vortex: directions turn around the patch centre and tilt
// towards the viewer, magnitudes grow outwards, so every texture shows its poles and marks.
constexpr int kPatch = 3;
constexpr float kSpacing = 1.0f;
constexpr float kGlyphSize = 0.42f;
constexpr std::uint64_t kGallerySeed = 6;  // Table 6.1

scene::GlyphSet vortexPatch() {
  scene::GlyphSet g;
  for (int j = 0; j < kPatch; ++j) {
    for (int i = 0; i < kPatch; ++i) {
      const glm::vec3 p((i - 1) * kSpacing, (j - 1) * kSpacing, 0.0f);
      const float angle = std::atan2(p.y, p.x) + std::numbers::pi_v<float> / 2.0f;
      const glm::vec3 dir = glm::normalize(glm::vec3(std::cos(angle), std::sin(angle), 0.6f));
      const float magnitude = 0.35f + 0.65f * glm::length(p) / std::sqrt(2.0f);
      materials::ColorMapping viridis;
      viridis.colormap = &materials::Colormap::byName("viridis");
      g.push(p, dir, magnitude, kGlyphSize, scene::packColor(viridis(magnitude), 1.0f));
    }
  }
  return g;
}

// Offsets every tile of a cell into its place in the whole figure.
class CellSink final : public tracer::TileSink {
 public:
  CellSink(tracer::ImageFilm& figure, int x0, int y0) : figure_(figure), x0_(x0), y0_(y0) {}
  void consume(const tracer::TileBuffer& tile) override {
    tracer::TileBuffer moved = tile;
    moved.rect = {tile.rect.x0 + x0_, tile.rect.y0 + y0_, tile.rect.x1 + x0_, tile.rect.y1 + y0_};
    figure_.consume(moved);
  }

 private:
  tracer::ImageFilm& figure_;
  int x0_, y0_;
};

}  // namespace

int runGallery(const GalleryOptions& o) {
  try {
    const std::filesystem::path out = std::filesystem::absolute(o.output);
    tracer::checkOutputWritable(out);
    const int cols = static_cast<int>(kTextures.size());
    const int rows = static_cast<int>(kShapes.size());
    tracer::ImageFilm figure(cols * o.cell, rows * o.cell);
    const scene::GlyphSet glyphs = vortexPatch();

    scene::Scene view;
    view.output.width = view.output.height = o.cell;
    view.camera.position = glm::dvec3(1.6, -3.2, 3.4);
    view.camera.lookAt = glm::dvec3(0.0);
    view.camera.fov = 38.0;
    view.glyphs.halo.style = scene::HaloStyle::Hard;
    view.glyphs.halo.width = 0.08;
    const tracer::Camera camera(view.camera, o.cell, o.cell);
    const tracer::Sampler sampler(kGallerySeed);
    const tracer::PixelFilter filter(scene::PixelFilter::Gaussian, 1.5f);

    for (int r = 0; r < rows; ++r) {
      view.glyphs.shape = kShapes[static_cast<std::size_t>(r)];
      const tracer::EmbreeScene embree(glyphs, frame::geometryParamsFor(view), o.threads);
      for (int c = 0; c < cols; ++c) {
        frame::ShadingSettings s;
        s.texture = kTextures[static_cast<std::size_t>(c)];
        s.textures.dipole = view.glyphs.shape == scene::GlyphShape::Sphere
                                ? materials::kSphereDipole
                                : materials::kEllipsoidDipole;
        s.aoSamples = o.aoSamples;
        s.aoDistance = 3.0f * kGlyphSize;
        s.lightDirection = glm::normalize(glm::vec3(-0.4f, -0.6f, 1.0f));
        s.flatGlyphs = view.glyphs.shape == scene::GlyphShape::Square;
        if (view.glyphs.shape == scene::GlyphShape::Triglyph) {
          s.celBands = 3;
          s.edgeWidth = 0.03f;
        }
        const tracer::Integrator integrator(embree, s, sampler);
        tracer::RenderSettings rs;
        rs.width = rs.height = o.cell;
        rs.samples = o.samples;
        rs.threads = o.threads;
        const tracer::Renderer renderer(camera, integrator, filter, sampler, rs);
        CellSink sink(figure, c * o.cell, r * o.cell);
        renderer.render(sink);
        if (!o.quiet) std::fprintf(stderr, "gallery: cell %d/%d\n", r * cols + c + 1, rows * cols);
      }
    }
    tracer::ImageMetadata meta;
    meta.version = kVersion;
    meta.seed = kGallerySeed;
    meta.resolvedScene =
        "# glyphtrace gallery: rows sphere, ellipsoid, comet, arrow, triglyph, "
        "square, twig; columns flat, diffuse, dipole, cross, rings\n";
    tracer::writeImage(out, figure, {}, meta);
    if (!o.quiet) std::fprintf(stderr, "glyphtrace: wrote %s\n", out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace gt::tools
