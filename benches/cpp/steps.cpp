// Build: g++ -std=c++17 -O3 -march=haswell -DNDEBUG -isystem /usr/include/eigen3 -I../shared/anchors/cpp-minimal -o steps_cpp benches/cpp/steps.cpp
// (add -ffp-contract=off for the no-FMA column). Run as benches/examples/steps.rs: valgrind --tool=callgrind ./steps_cpp 100000 ctrl (loop, manoeuvre).
// Callgrind driver for cpp-minimal (mine.hpp): N controller calls, N closed-loop steps from one
// state, or a chain of N closed-loop steps from rest (as bench_mine's manoeuvre).
#include <cstdio>
#include <cstdlib>
#include <string>
#include "mine.hpp"
#include "common.hpp"
using namespace mine;
int main(int argc, char** argv) {
    const long n = argc > 1 ? std::atol(argv[1]) : 100000;
    const std::string mode = argc > 2 ? argv[2] : "loop";
    const Params<double> P = make_params();
    X18<double> x0 = initial_state(P);
    x0.segment<3>(0) << 1.3, -0.7, 2.1;
    x0.segment<3>(3) << 0.4, 0.3, -0.2;
    x0.segment<3>(15) << 0.2, -0.1, 0.3;
    double acc = 0;
    if (mode == "ctrl") {
        for (long i = 0; i < n; ++i) { anchors::do_not_optimize(x0); V4<double> u = control(P, x0); acc += u(0); }
    } else if (mode == "loop") {
        for (long i = 0; i < n; ++i) { anchors::do_not_optimize(x0); X18<double> x = x0; rk4_lie<double, false>(P, x, control(P, x)); acc += x(0); }
    } else {
        X18<double> x = initial_state(P);
        for (long i = 0; i < n; ++i) { V4<double> u = control(P, x); rk4_lie<double, false>(P, x, u); }
        acc = x(0);
    }
    std::printf("%g\n", acc);
}
