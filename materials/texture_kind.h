// The glyph textures (§2.2): one enum for the scene, the tracer and the preview.
#pragma once

namespace gt::materials {

enum class TextureKind { Flat, Diffuse, Dipole, Cross, Rings };

}  // namespace gt::materials
