// Every enumerated scene value as a scene file spells it, in the enum's own order: the one list
// that the parser reads, toToml writes, and the preview's combo boxes offer (their index is the
// enum's value). docs/scene-format.md gives each key's meaning.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "scene/scene.h"

namespace gt::scene {

template <class E>
struct EnumName {
  std::string_view name;
  E value;
};

inline constexpr std::array kPixelFilterNames{
    EnumName<PixelFilter>{"box", PixelFilter::Box},
    EnumName<PixelFilter>{"tent", PixelFilter::Tent},
    EnumName<PixelFilter>{"gaussian", PixelFilter::Gaussian},
    EnumName<PixelFilter>{"mitchell", PixelFilter::Mitchell},
    EnumName<PixelFilter>{"blackman-harris", PixelFilter::BlackmanHarris},
};
inline constexpr std::array kPixelTypeNames{
    EnumName<PixelType>{"auto", PixelType::Auto},
    EnumName<PixelType>{"uint8", PixelType::UInt8},
    EnumName<PixelType>{"uint16", PixelType::UInt16},
    EnumName<PixelType>{"half", PixelType::Half},
    EnumName<PixelType>{"float", PixelType::Float},
};
inline constexpr std::array kProjectionNames{
    EnumName<Projection>{"perspective", Projection::Perspective},
    EnumName<Projection>{"orthographic", Projection::Orthographic},
};
inline constexpr std::array kStfNames{
    EnumName<SourceTimeFunction>{"gaussian", SourceTimeFunction::Gaussian},
    EnumName<SourceTimeFunction>{"brune", SourceTimeFunction::Brune},
};
inline constexpr std::array kSampleTypeNames{
    EnumName<SampleType>{"float32", SampleType::Float32},
    EnumName<SampleType>{"float64", SampleType::Float64},
};
inline constexpr std::array kByteOrderNames{
    EnumName<ByteOrder>{"little", ByteOrder::Little},
    EnumName<ByteOrder>{"big", ByteOrder::Big},
};
inline constexpr std::array kDataSourceNames{
    EnumName<DataSourceKind>{"quake", DataSourceKind::Quake},
    EnumName<DataSourceKind>{"raw", DataSourceKind::Raw},
    EnumName<DataSourceKind>{"npy", DataSourceKind::Npy},
    EnumName<DataSourceKind>{"vtk", DataSourceKind::Vtk},
    EnumName<DataSourceKind>{"table", DataSourceKind::Table},
    EnumName<DataSourceKind>{"hdf5", DataSourceKind::Hdf5},
    EnumName<DataSourceKind>{"xdmf", DataSourceKind::Xdmf},
    EnumName<DataSourceKind>{"memory", DataSourceKind::Memory},
};
inline constexpr std::array kHdf5PresetNames{
    EnumName<Hdf5Preset>{"none", Hdf5Preset::None},
    EnumName<Hdf5Preset>{"gadget", Hdf5Preset::Gadget},
};
inline constexpr std::array kShapeNames{
    EnumName<GlyphShape>{"sphere", GlyphShape::Sphere},
    EnumName<GlyphShape>{"ellipsoid", GlyphShape::Ellipsoid},
    EnumName<GlyphShape>{"comet", GlyphShape::Comet},
    EnumName<GlyphShape>{"arrow", GlyphShape::Arrow},
    EnumName<GlyphShape>{"triglyph", GlyphShape::Triglyph},
    EnumName<GlyphShape>{"square", GlyphShape::Square},
    EnumName<GlyphShape>{"twig", GlyphShape::Twig},
};
inline constexpr std::array kVisibilityTargetNames{
    EnumName<VisibilityTarget>{"scale", VisibilityTarget::Scale},
    EnumName<VisibilityTarget>{"opacity", VisibilityTarget::Opacity},
    EnumName<VisibilityTarget>{"both", VisibilityTarget::Both},
};
inline constexpr std::array kSubsampleMethodNames{
    EnumName<SubsampleMethod>{"none", SubsampleMethod::None},
    EnumName<SubsampleMethod>{"random", SubsampleMethod::Random},
    EnumName<SubsampleMethod>{"uniform", SubsampleMethod::Uniform},
};
inline constexpr std::array kHaloStyleNames{
    EnumName<HaloStyle>{"none", HaloStyle::None},
    EnumName<HaloStyle>{"hard", HaloStyle::Hard},
    EnumName<HaloStyle>{"soft", HaloStyle::Soft},
};
inline constexpr std::array kHaloUnitNames{
    EnumName<HaloUnits>{"size", HaloUnits::Size},
    EnumName<HaloUnits>{"pixels", HaloUnits::Pixels},
    EnumName<HaloUnits>{"mm", HaloUnits::Millimetres},
    EnumName<HaloUnits>{"pt", HaloUnits::Points},
    EnumName<HaloUnits>{"in", HaloUnits::Inches},
};
inline constexpr std::array kArrowBaseNames{
    EnumName<ArrowBase>{"centred", ArrowBase::Centred},
    EnumName<ArrowBase>{"at_centre", ArrowBase::AtCentre},
};
inline constexpr std::array kTextureNames{
    EnumName<Texture>{"flat", Texture::Flat},     EnumName<Texture>{"diffuse", Texture::Diffuse},
    EnumName<Texture>{"dipole", Texture::Dipole}, EnumName<Texture>{"cross", Texture::Cross},
    EnumName<Texture>{"rings", Texture::Rings},
};
inline constexpr std::array kScaleNames{
    EnumName<ScaleMapping>{"linear", ScaleMapping::Linear},
    EnumName<ScaleMapping>{"log", ScaleMapping::Log},
    EnumName<ScaleMapping>{"power", ScaleMapping::Power},
    EnumName<ScaleMapping>{"exponential", ScaleMapping::Exponential},
    EnumName<ScaleMapping>{"uniform", ScaleMapping::Uniform},
    EnumName<ScaleMapping>{"bezier", ScaleMapping::Bezier},
    EnumName<ScaleMapping>{"linear_history", ScaleMapping::LinearHistory},
    EnumName<ScaleMapping>{"orientation_difference", ScaleMapping::OrientationDifference},
};
inline constexpr std::array kOrientationNames{
    EnumName<OrientationSource>{"velocity", OrientationSource::Velocity},
    EnumName<OrientationSource>{"acceleration", OrientationSource::Acceleration},
    EnumName<OrientationSource>{"displacement", OrientationSource::Displacement},
    EnumName<OrientationSource>{"curl", OrientationSource::Curl},
    EnumName<OrientationSource>{"magnitude_gradient", OrientationSource::MagnitudeGradient},
};
inline constexpr std::array kAutoRangeNames{
    EnumName<AutoRange>{"frame", AutoRange::Frame},
    EnumName<AutoRange>{"series", AutoRange::Series},
};
inline constexpr std::array kContextTextureNames{
    EnumName<ContextTexture>{"diffuse", ContextTexture::Diffuse},
    EnumName<ContextTexture>{"flat", ContextTexture::Flat},
};
inline constexpr std::array kLatticeKindNames{
    EnumName<LatticeKind>{"full", LatticeKind::Full},
    EnumName<LatticeKind>{"kelp", LatticeKind::Kelp},
};
inline constexpr std::array kAxisNames{
    EnumName<int>{"x", 0},
    EnumName<int>{"y", 1},
    EnumName<int>{"z", 2},
};
inline constexpr std::array kPlaneKindNames{
    EnumName<PlaneKind>{"color", PlaneKind::Color},
    EnumName<PlaneKind>{"map", PlaneKind::Map},
    EnumName<PlaneKind>{"fault", PlaneKind::Fault},
};
inline constexpr std::array kCornerNames{
    EnumName<Corner>{"top-left", Corner::TopLeft},
    EnumName<Corner>{"top-right", Corner::TopRight},
    EnumName<Corner>{"bottom-left", Corner::BottomLeft},
    EnumName<Corner>{"bottom-right", Corner::BottomRight},
};
inline constexpr std::array kLengthUnitNames{
    EnumName<LengthUnits>{"pixels", LengthUnits::Pixels},
    EnumName<LengthUnits>{"mm", LengthUnits::Millimetres},
    EnumName<LengthUnits>{"pt", LengthUnits::Points},
    EnumName<LengthUnits>{"in", LengthUnits::Inches},
};
inline constexpr std::array kOrientationStyleNames{
    EnumName<OrientationStyle>{"triad", OrientationStyle::Triad},
    EnumName<OrientationStyle>{"north", OrientationStyle::North},
};
inline constexpr std::array kBarOrientationNames{
    EnumName<BarOrientation>{"vertical", BarOrientation::Vertical},
    EnumName<BarOrientation>{"horizontal", BarOrientation::Horizontal},
};
inline constexpr std::array kAoModeNames{
    EnumName<AoMode>{"darken", AoMode::Darken},
    EnumName<AoMode>{"lighten", AoMode::Lighten},
};
inline constexpr std::array kSsaoMethodNames{
    EnumName<SsaoMethod>{"thesis", SsaoMethod::Thesis},
    EnumName<SsaoMethod>{"hemisphere", SsaoMethod::Hemisphere},
};
inline constexpr std::array kOrientationMetricNames{
    EnumName<OrientationMetric>{"spherical", OrientationMetric::Spherical},
    EnumName<OrientationMetric>{"angle", OrientationMetric::Angle},
};
inline constexpr std::array kZeroVectorNames{
    EnumName<ZeroVectorLook>{"hide", ZeroVectorLook::Hide},
    EnumName<ZeroVectorLook>{"dot", ZeroVectorLook::Dot},
};

// Entry i names the enum value i, so an index into the list is the value (the preview's combos).
template <class E, std::size_t N>
constexpr bool inEnumOrder(const std::array<EnumName<E>, N>& names) {
  for (std::size_t i = 0; i < N; ++i)
    if (static_cast<std::size_t>(names[i].value) != i) return false;
  return true;
}
static_assert(inEnumOrder(kPixelFilterNames));
static_assert(inEnumOrder(kPixelTypeNames));
static_assert(inEnumOrder(kProjectionNames));
static_assert(inEnumOrder(kStfNames));
static_assert(inEnumOrder(kSampleTypeNames));
static_assert(inEnumOrder(kHdf5PresetNames));
static_assert(inEnumOrder(kByteOrderNames));
static_assert(inEnumOrder(kDataSourceNames));
static_assert(inEnumOrder(kShapeNames));
static_assert(inEnumOrder(kVisibilityTargetNames));
static_assert(inEnumOrder(kHaloStyleNames));
static_assert(inEnumOrder(kSubsampleMethodNames));
static_assert(inEnumOrder(kHaloUnitNames));
static_assert(inEnumOrder(kArrowBaseNames));
static_assert(inEnumOrder(kTextureNames));
static_assert(inEnumOrder(kScaleNames));
static_assert(inEnumOrder(kOrientationNames));
static_assert(inEnumOrder(kAutoRangeNames));
static_assert(inEnumOrder(kContextTextureNames));
static_assert(inEnumOrder(kLatticeKindNames));
static_assert(inEnumOrder(kPlaneKindNames));
static_assert(inEnumOrder(kCornerNames));
static_assert(inEnumOrder(kBarOrientationNames));
static_assert(inEnumOrder(kLengthUnitNames));
static_assert(inEnumOrder(kOrientationStyleNames));
static_assert(inEnumOrder(kAoModeNames));
static_assert(inEnumOrder(kSsaoMethodNames));
static_assert(inEnumOrder(kOrientationMetricNames));
static_assert(inEnumOrder(kZeroVectorNames));

// The name list of each enum, found by the enum's type (the schema's generic enum rows).
constexpr const auto& enumNames(PixelFilter) {
  return kPixelFilterNames;
}
constexpr const auto& enumNames(PixelType) {
  return kPixelTypeNames;
}
constexpr const auto& enumNames(Projection) {
  return kProjectionNames;
}
constexpr const auto& enumNames(SourceTimeFunction) {
  return kStfNames;
}
constexpr const auto& enumNames(SampleType) {
  return kSampleTypeNames;
}
constexpr const auto& enumNames(ByteOrder) {
  return kByteOrderNames;
}
constexpr const auto& enumNames(Hdf5Preset) {
  return kHdf5PresetNames;
}
constexpr const auto& enumNames(DataSourceKind) {
  return kDataSourceNames;
}
constexpr const auto& enumNames(GlyphShape) {
  return kShapeNames;
}
constexpr const auto& enumNames(VisibilityTarget) {
  return kVisibilityTargetNames;
}
constexpr const auto& enumNames(SubsampleMethod) {
  return kSubsampleMethodNames;
}
constexpr const auto& enumNames(HaloStyle) {
  return kHaloStyleNames;
}
constexpr const auto& enumNames(HaloUnits) {
  return kHaloUnitNames;
}
constexpr const auto& enumNames(ArrowBase) {
  return kArrowBaseNames;
}
constexpr const auto& enumNames(Texture) {
  return kTextureNames;
}
constexpr const auto& enumNames(ScaleMapping) {
  return kScaleNames;
}
constexpr const auto& enumNames(OrientationSource) {
  return kOrientationNames;
}
constexpr const auto& enumNames(AutoRange) {
  return kAutoRangeNames;
}
constexpr const auto& enumNames(ContextTexture) {
  return kContextTextureNames;
}
constexpr const auto& enumNames(LatticeKind) {
  return kLatticeKindNames;
}
constexpr const auto& enumNames(PlaneKind) {
  return kPlaneKindNames;
}
constexpr const auto& enumNames(Corner) {
  return kCornerNames;
}
constexpr const auto& enumNames(BarOrientation) {
  return kBarOrientationNames;
}
constexpr const auto& enumNames(LengthUnits) {
  return kLengthUnitNames;
}
constexpr const auto& enumNames(OrientationStyle) {
  return kOrientationStyleNames;
}
constexpr const auto& enumNames(AoMode) {
  return kAoModeNames;
}
constexpr const auto& enumNames(SsaoMethod) {
  return kSsaoMethodNames;
}
constexpr const auto& enumNames(OrientationMetric) {
  return kOrientationMetricNames;
}
constexpr const auto& enumNames(ZeroVectorLook) {
  return kZeroVectorNames;
}

// The names as C strings, in enum order (the names are string literals, so each is terminated).
template <class E, std::size_t N>
constexpr std::array<const char*, N> namesAsCStrings(const std::array<EnumName<E>, N>& names) {
  std::array<const char*, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = names[i].name.data();
  return out;
}

}  // namespace gt::scene
