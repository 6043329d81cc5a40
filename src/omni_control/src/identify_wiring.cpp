// identify_wiring URDF_FILE < TRIALS: the wiring of the wheels from body motions seen by the
// camera (omni_control::identifyWiring), for `check_wheels --camera`. Each line of TRIALS is one
// motion: the body displacement commanded and the one the camera saw, in the body frame at the
// start (m, m, rad): "cx cy cw ox oy ow"; or one push of a wheel on its own, the joint's index
// in the URDF's default wheel joints, the angle it turned (rad) and the displacement seen:
// "push j angle ox oy ow". Prints, a line each: "station_of" and "sign" (one value
// per joint of the URDF's default wheel joints, in their order), "cost", "runner_up" (m²) and
// "confident" (0 or 1: the next-best wiring misfits at least 1.5x as much). Exit 0, or 2 with
// the reason on stderr.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "omni_control/kinematics.hpp"
#include "omni_control/wiring_identification.hpp"
#include "omni_description/urdf_geometry.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: identify_wiring URDF_FILE < TRIALS (lines: cx cy cw ox oy ow)\n";
    return 2;
  }
  try {
    std::ifstream in(argv[1]);
    if (!in) throw std::runtime_error(std::string("cannot read the URDF '") + argv[1] + "'");
    std::stringstream urdf;
    urdf << in.rdbuf();
    const auto wheels = omni_description::wheelGeometryFromUrdf(urdf.str(), omni_description::defaultWheelJoints());
    double length = 0.0;
    for (const auto& w : wheels) length += w.position.norm() / wheels.size();
    const omni_control::OmniKinematics kinematics(wheels);
    std::vector<omni_control::WiringTrial> trials;
    std::vector<omni_control::WiringPush> pushes;
    std::string line;
    while (std::getline(std::cin, line)) {
      std::istringstream fields(line);
      if (line.rfind("push", 0) == 0) {
        std::string word;
        omni_control::WiringPush p;
        if (!(fields >> word >> p.joint >> p.angle >> p.observed.x >> p.observed.y >> p.observed.yaw))
          throw std::runtime_error("a push line is not 'push j angle ox oy ow': '" + line + "'");
        pushes.push_back(p);
        continue;
      }
      omni_control::WiringTrial t;
      if (!(fields >> t.commanded.vx >> t.commanded.vy >> t.commanded.wz >> t.observed.vx >> t.observed.vy >>
            t.observed.wz)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        throw std::runtime_error("a trial line is not six numbers: '" + line + "'");
      }
      trials.push_back(t);
    }
    const omni_control::Wiring w = omni_control::identifyWiring(kinematics, trials, length, pushes);
    std::printf("station_of");
    for (const std::size_t s : w.station_of) std::printf(" %zu", s);
    std::printf("\nsign");
    for (const int s : w.sign) std::printf(" %d", s);
    // Wheels that fight (a mirrored unit, swapped cables) move the base unlike the least-squares
    // model: on the simulated carpet, with the pushes, the next-best wiring misfits 4.3x the best
    // with a unit mirrored and two cables swapped, 7.6x with the cables alone (healthy: 223x).
    // Equal misfits (motions that cannot tell them apart) stay refused.
    constexpr double kConfidence = 1.5;
    std::printf("\ncost %.9g\nrunner_up %.9g\nconfident %d\n", w.cost, w.runner_up,
                omni_control::confident(w, kConfidence) ? 1 : 0);
  } catch (const std::exception& e) {
    std::cerr << "identify_wiring: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
