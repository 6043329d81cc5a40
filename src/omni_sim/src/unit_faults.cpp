#include "omni_sim/unit_faults.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace omni_sim {

std::string validate(const UnitFaults& f) {
  if (f.cpr_scale != 0.0 && !(std::isfinite(f.cpr_scale) && f.cpr_scale > 0.0 && f.cpr_scale <= 100.0)) {
    std::ostringstream s;
    s << "cpr_scale is " << f.cpr_scale << "; allowed: (0, 100], or 0 for unchanged";
    return s.str();
  }
  return "";
}

void apply(const UnitFaults& f, MotorDriver& driver) {
  if (const std::string e = validate(f); !e.empty()) throw std::invalid_argument(e);
  driver.setStalled(f.stalled);
  if (f.encoder_glitch != 0) driver.injectEncoderGlitch(f.encoder_glitch);
  driver.setEncoderReversed(f.reverse_encoder);
  driver.setMirrored(f.mirrored);
  if (f.cpr_scale != 0.0) driver.setCprScale(f.cpr_scale);
}

std::string describe(const MotorDriver& driver) {
  std::ostringstream s;
  auto item = [&s](const std::string& text) { s << (s.tellp() > 0 ? ", " : "") << text; };
  if (driver.stalled()) item("stalled");
  if (driver.encoderReversed()) item("encoder reversed");
  if (driver.mirrored()) item("motor and encoder mirrored");
  if (driver.cprScale() != 1.0) item("counts per turn x" + std::to_string(driver.cprScale()));
  return s.tellp() > 0 ? s.str() : "healthy";
}

}  // namespace omni_sim
