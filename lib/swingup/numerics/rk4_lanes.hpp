#pragma once
// One classical RK4 step on a state whose scalars are lanes (lanes.hpp): each lane its
// own time and step. The operations are those of Boost.Odeint's runge_kutta4 (its
// explicit_generic_rk with the classical tableau, on vector_space_algebra), in the same
// order, zero coefficients included: a lane's step is bit for bit the step the scalar
// closed loop takes (closed_loop.cpp's FixedStepper; tests/test_lanes.cpp).
namespace swingup {

/// x <- one RK4 step of dx/dt = f(x, t) from t with step dt; f(x, dxdt, t) writes dxdt.
template <class State, class Time, class F>
void rk4_lanes_step(F&& f, State& x, Time t, Time dt) {
  // The tableau as odeint holds it: a = {1/2}, {0, 1/2}, {0, 0, 1}; b = {1/6, 1/3, 1/3, 1/6};
  // c = {0, 1/2, 1/2, 1}; each coefficient times dt once per step.
  const Time a2 = Time(1.0 / 2.0) * dt, zero = Time(0.0) * dt, one = Time(1.0) * dt;
  const Time b1 = Time(1.0 / 6.0) * dt, b2 = Time(1.0 / 3.0) * dt;
  const Time unit(1.0);
  State k1, k2, k3, k4, y;
  f(x, k1, t);
  for (int i = 0; i < x.size(); ++i) y(i) = unit * x(i) + a2 * k1(i);
  f(y, k2, t + Time(1.0 / 2.0) * dt);
  for (int i = 0; i < x.size(); ++i) y(i) = unit * x(i) + zero * k1(i) + a2 * k2(i);
  f(y, k3, t + Time(1.0 / 2.0) * dt);
  for (int i = 0; i < x.size(); ++i) y(i) = unit * x(i) + zero * k1(i) + zero * k2(i) + one * k3(i);
  f(y, k4, t + Time(1.0) * dt);
  for (int i = 0; i < x.size(); ++i) x(i) = unit * x(i) + b1 * k1(i) + b2 * k2(i) + b2 * k3(i) + b1 * k4(i);
}

}  // namespace swingup
