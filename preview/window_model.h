// What the preview window (preview/window.h) does to a scene, without GL or a display, so it can
// be tested on its own: the camera controls (orbit, pan, zoom, projection), which edits need the
// frame prepared again and which only a redraw, the round trip through the parser that rejects
// invalid values, and the save.
//
// The camera controls edit scene::CameraSettings (position, look_at, up, fov, view_height)
// exactly as a scene file holds them, so the tracer frames a saved file exactly as the window
// showed it. They need an explicit camera: position and look_at set, and view_height for an
// orthographic one (explicitCamera fills them from a resolved scene).
#pragma once

#include <filesystem>
#include <string>

#include "scene/scene.h"

namespace gt::preview {

// Left drag: the eye turns about look_at, by this many degrees per pixel of drag: horizontally
// about the camera's up vector (drag right: the eye moves left, so the scene turns right),
// vertically about the image's right axis (drag down: the eye rises).
inline constexpr double kOrbitDegreesPerPixel = 0.25;
// The eye stays at least this many degrees from the up vector (looking straight along it
// leaves the image's right axis undefined).
inline constexpr double kOrbitPoleDegrees = 1.0;
// One wheel step towards the scene multiplies the eye's distance to look_at (perspective) or
// view_height (orthographic) by this; away from it divides by it.
inline constexpr double kZoomPerWheelStep = 0.9;

// `edited`'s camera with what it leaves unset (position, look_at, view_height) taken from
// `resolved`, the same scene as prepared (frame::PreparedFrame::resolved).
scene::CameraSettings explicitCamera(const scene::CameraSettings& edited,
                                     const scene::CameraSettings& resolved);

// The controls; `camera` must be explicit (see above).
void orbit(scene::CameraSettings& camera, double dxPixels, double dyPixels);
// A drag of (dx, dy) pixels (y down) moves eye and look_at together so that the point at
// look_at follows the cursor, for a view `viewportHeight` pixels tall.
void pan(scene::CameraSettings& camera, double dxPixels, double dyPixels, double viewportHeight);
// `steps` > 0 zooms in (the wheel turned away from the user).
void zoom(scene::CameraSettings& camera, double steps);
// Switches projection keeping the framing of the plane through look_at: view_height =
// 2 · distance · tan(fov / 2), and back (the eye moves along the view axis to that distance).
void setProjection(scene::CameraSettings& camera, scene::Projection projection);

// How much of the preview an edit from `before` to `after` invalidates (sourcePath and
// sourceText are not settings: they are ignored).
enum class EditKind {
  None,
  Redraw,  // camera (explicit), lighting except the depth cues, output except the image size,
           // colorbar, [preview]: the prepared glyphs still stand
  Time,    // only data.time / data.timestep: the next frame of the same sequence
  Prepare  // anything else (data, filters, glyphs, context, ...): frame::prepareFrame again
};
EditKind classifyEdit(const scene::Scene& before, const scene::Scene& after);

// Copies what a Redraw edit may change from `edited` into `resolved` (keeping the resolved
// values of what `edited` leaves unset), so the frame prepared earlier is drawn as `edited`
// would be.
void applyRedrawEdits(scene::Scene& resolved, const scene::Scene& edited);

// The scene through scene::toToml and scene::parseScene, so every value is checked as if it
// came from a file; sourcePath is kept. Throws scene::SceneError with the parser's message,
// which names the text kEditedSceneName (e.g. "the edited scene:12:8: glyphs.size: ...").
inline constexpr const char* kEditedSceneName = "the edited scene";
scene::Scene validated(const scene::Scene& edited);

// What saveScene wrote.
struct SavedScene {
  std::string text;       // the file's new text
  std::string rewritten;  // why the whole scene was written (toToml); empty: only changed keys
};

// Writes `scene` to `path` atomically (scene::writeTextFile), after checking that it parses
// back (validated); throws scene::SceneError (nothing written) or scene::OutputError. With
// `fileText`, the text the scene was loaded from (or last saved as), the file keeps that text:
// only the keys whose values changed are edited (scene::editSceneText), so comments, order and
// untouched values stay byte for byte. Without it, or where editSceneText cannot, the file is
// toToml(scene): every key, defaults filled in, no comments.
SavedScene saveScene(const scene::Scene& scene, const std::filesystem::path& path,
                     const std::string& fileText = {});

}  // namespace gt::preview
