// Explicit Runge-Kutta methods as Butcher tableaux (Hairer, Norsett, Wanner, Solving ODEs I, II.1).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace iauv {

struct ButcherTableau {
  std::string name;
  int order = 0;
  std::vector<std::vector<double>> a;  // lower-triangular stage coefficients
  std::vector<double> b;               // weights
  std::vector<double> c;               // nodes
};

inline ButcherTableau butcher_tableau(const std::string& scheme) {
  if (scheme == "dormand_prince5") {
    // The 5th-order solution of the Dormand-Prince 5(4) pair, used at a fixed step: Simulink's ode5
    // (Table 7). Six stages per step (the seventh, FSAL, stage only serves error estimation).
    return {"dormand_prince5",
            5,
            {{},
             {1.0 / 5.0},
             {3.0 / 40.0, 9.0 / 40.0},
             {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
             {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
             {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0}},
            {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0},
            {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0}};
  }
  if (scheme == "rk4") {
    return {"rk4", 4, {{}, {0.5}, {0.0, 0.5}, {0.0, 0.0, 1.0}}, {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0},
            {0.0, 0.5, 0.5, 1.0}};
  }
  if (scheme == "heun2") {
    return {"heun2", 2, {{}, {1.0}}, {0.5, 0.5}, {0.0, 1.0}};
  }
  if (scheme == "euler") {
    return {"euler", 1, {{}}, {1.0}, {0.0}};
  }
  throw std::invalid_argument("unknown integration scheme '" + scheme +
                              "' (dormand_prince5, rk4, heun2, euler)");
}

}  // namespace iauv
