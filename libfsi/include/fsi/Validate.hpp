#pragma once
/// \file Validate.hpp
/// The checks of a whole case beyond sph::validate() (the fluid's own): the
/// structures' numeric ranges (one table, paramRanges(), which the case
/// schema takes its ranges from, as it takes the fluid's from
/// sph::paramRanges()), the solids' coupling, geometry that cannot be what
/// the user meant (fluid outside its tank, a structure sunk into a wall, a
/// probe inside a body, a wall-pressure probe on no face) and a solid's
/// stiffness against the case's water (a warning). The case reader
/// reports each at its key's line; fsi::Driver runs them on any case, so
/// that a case made of parameter structs (the coupler API) gets the same
/// errors.
#include <fsi/Case.hpp>
#include <sph/Params.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace fsi {

/// One problem of a case.
struct CaseIssue {
  /// The case-file key it concerns: "solid[0].youngs_modulus",
  /// "fluid_block[1].max", "body[0]" (the entry); "" for the case.
  std::string key;
  std::string message;   ///< what is wrong and how to fix it
  bool warning = false;  ///< plausible but suspicious: reported, not refused
};

/// The allowed range of one numeric parameter of the structures and the
/// run, by its case-file key ("body.layers", "solid.youngs_modulus").
struct ParamRange {
  const char* key;
  sph::Range range;
  /// The values in a case: one per entry of an array of tables, none
  /// where the parameter does not apply (a body's mass given by density).
  std::vector<double> (*values)(const Case&);
  const char* why = "";
};
const std::vector<ParamRange>& paramRanges();
/// The range of `key`; throws fsi::Error for a key the table lacks.
const sph::Range& paramRange(std::string_view key);

/// Every issue of a case (errors and warnings, in the order of the case
/// file's sections), the fluid's own ranges excepted (sph::validate).
std::vector<CaseIssue> checkCase(const Case& c);

/// sph::validate() of the fluid, then checkCase(): throws CaseError
/// ("key 'K': ...") at the first error; returns the warnings' messages.
std::vector<std::string> validate(const Case& c);

}  // namespace fsi
