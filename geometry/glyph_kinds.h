// Enumerations of geometry that a scene names: one enum for each, which the scene reads and the
// shapes use (the arrow's base, §2.1.4; the lattice's kind, §3.1).
#pragma once

namespace gt::geometry {

enum class ArrowBase { Centred, AtCentre };
enum class LatticeKind { Full, Kelp };

}  // namespace gt::geometry
