"""The paper's tank in PySPH, for the particle-steps/s comparison in docs/performance.md.

Same geometry as sloshsph's `bench` at refinement factor k: a 1 m x 1 m tank, 0.5 m of water,
spacing 0.02/k m on a square lattice, three layers of fixed wall particles around it (roof
included), h = 1.3 dx, cubic spline kernel, WCSPH with gamma = 7, c0 = 26.6 m/s, alpha = 0.01,
gravity only, fixed dt = 0.25 h / c0. Summation density is used, as in sloshsph.

    python pysph_tank.py --factor 4 --steps 100 [--openmp]

prints particles, steps, seconds and particle-steps per second of `solve()` alone (a first short
run compiles the generated code; set-up is not timed).
"""
import sys
import time

import numpy as np
from pysph.base.kernels import CubicSpline
from pysph.base.utils import get_particle_array_wcsph
from pysph.solver.application import Application
from pysph.sph.scheme import WCSPHScheme


def lattice(x0, x1, y0, y1, dx):
    xs = np.arange(x0 + dx / 2, x1, dx)
    ys = np.arange(y0 + dx / 2, y1, dx)
    x, y = np.meshgrid(xs, ys)
    return x.ravel(), y.ravel()


class Tank(Application):
    def initialize(self):
        self.k = 1
        self.steps = 100

    def add_user_options(self, group):
        group.add_argument("--factor", type=int, default=1)
        group.add_argument("--steps", type=int, default=100)

    def consume_user_options(self):
        self.k = self.options.factor
        self.steps = self.options.steps
        self.dx = 0.02 / self.k
        # PySPH's predictor-corrector needs a Courant number below 1: 0.25 h / c0.
        self.dt = 0.25 * 1.3 * self.dx / 26.6

    def create_particles(self):
        dx = self.dx
        xf, yf = lattice(0.0, 1.0, 0.0, 0.5, dx)
        # Three layers outside the 1 x 1 box, corners included: the box grown by 3 dx minus the box.
        xa, ya = lattice(-3 * dx, 1.0 + 3 * dx, -3 * dx, 1.0 + 3 * dx, dx)
        inside = (xa > 0) & (xa < 1.0) & (ya > 0) & (ya < 1.0)
        xs, ys = xa[~inside], ya[~inside]
        m = 1000.0 * dx * dx
        h = 1.3 * dx
        fluid = get_particle_array_wcsph(name="fluid", x=xf, y=yf, m=m, h=h, rho=1000.0)
        solid = get_particle_array_wcsph(name="solid", x=xs, y=ys, m=m, h=h, rho=1000.0)
        self.scheme.setup_properties([fluid, solid])
        print("particles: fluid", fluid.get_number_of_particles(), "wall", solid.get_number_of_particles())
        return [fluid, solid]

    def create_scheme(self):
        return WCSPHScheme(
            ["fluid"], ["solid"], dim=2, rho0=1000.0, c0=26.6, h0=0.026, hdx=1.3,
            gamma=7.0, gy=-9.8, alpha=0.01, beta=0.0, summation_density=True,
        )

    def configure_scheme(self):
        self.scheme.configure(h0=1.3 * self.dx)
        self.scheme.configure_solver(
            kernel=CubicSpline(dim=2), dt=self.dt, tf=self.steps * self.dt,
            adaptive_timestep=False, pfreq=10 ** 9,
        )


def timed(argv, steps):
    """Seconds of app.solve() alone (set-up and compilation excluded)."""
    app = Tank()
    app.setup(argv + ["--steps", str(steps), "--disable-output", "-q"])
    t0 = time.time()
    app.solve()
    return time.time() - t0, app


if __name__ == "__main__":
    argv = sys.argv[1:]
    steps = 100
    if "--steps" in argv:
        i = argv.index("--steps")
        steps = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    timed(argv, 2)  # compiles (and caches) the generated code
    seconds, app = timed(argv, steps)
    n = sum(pa.get_number_of_particles() for pa in app.particles)
    print(f"particles {n} steps {steps} seconds {seconds:.3f} particle-steps/s {n * steps / seconds:.3e}")
