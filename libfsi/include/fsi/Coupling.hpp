#pragma once
/// \file Coupling.hpp
/// The time coupling of a structure with the fluid, for the case's solids
/// (SolidSpec) and an external code's structure (fsi::InterfaceOptions)
/// alike: explicit staggered (one pass per step or window), or implicit
/// sub-iterations to a converged interface motion, relaxed by Aitken's
/// dynamic factor or by IQN-ILS (Relaxation.hpp: the one fixed-point loop
/// both use).
namespace fsi {

enum class Coupling { Explicit, Aitken, IqnIls };

}  // namespace fsi
