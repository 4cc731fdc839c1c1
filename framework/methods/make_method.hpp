// Shared by the methods' factories: the method class for the scene's dimension.
#pragma once

#include <memory>
#include <stdexcept>

#include "core/errors.hpp"
#include "methods/method.hpp"
#include "scene/run_model.hpp"

namespace cf {

template <template <int> class MethodForDimension>
std::unique_ptr<Method> make_for_dimension(const RunModel& model) {
  try {
    if (model.scene().domain.dim == 2) return std::make_unique<MethodForDimension<2>>(model);
    return std::make_unique<MethodForDimension<3>>(model);
  } catch (const std::invalid_argument& e) {  // the neighbour search refuses the domain
    throw InputError(SourceLocation{model.scene().file, 0, 0, "domain"}, e.what());
  }
}

}  // namespace cf
