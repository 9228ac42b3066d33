#include "analysis/solve_records.hpp"

#include <iomanip>
#include <sstream>

namespace mortise {

std::string scientific(double value) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(3) << value;
  return out.str();
}

} // namespace mortise
