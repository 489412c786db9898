// Explicit instantiation of the core for both scalars: float flies, double is the host reference.
#include "qc/core/controller.hpp"
#include "qc/core/estimator.hpp"

namespace qc {
template class Controller<float>;
template class Controller<double>;
}  // namespace qc
