"""Cost of each friction law of the registry in the two compiled kernels (one run, ratios to eq. (1)).

Rig kernel (``brakefiv.rig.kernel.integrate``): a noise-free 70 km/h stop segment of 50 000 samples
at 80 kHz (200 000 internal steps). Brake model (``brakefiv.simulate.kernel.integrate``): the train
configuration at 30 km/h for 2 s (stable sliding for every law below). CPU time of the process
(``time.process_time``, robust against other jobs on a shared machine), best of ``--repeat``.

    python benchmarks/bench_laws.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import yaml

from brakefiv.laws import Friction
from brakefiv.rig import kernel as RK
from brakefiv.simulate import kernel as SK
from brakefiv.simulate import runs
from brakefiv.simulate.model import train_model

REPO = Path(__file__).resolve().parents[1]
#: a friction coefficient law of each registry entry (as tests/test_laws.py MU_LAWS)
LAWS = {
    "stribeck": [0.4012, 0.8965, 1.0803, 15.62],
    "stribeck_viscous": [0.4012, 0.8965, 1.0803, 15.62, 0.02],
    "coulomb_viscous": [0.45, 0.01],
    "coulomb_viscous_asym": [0.45, 0.01, 0.42, 0.012],
    "armstrong": [0.42, 0.6, 0.5, 1.2, 0.005],
}


def rig_ns_per_step(law: Friction, repeat: int) -> float:
    L, n = 4096, 50000
    rng = np.random.default_rng(0)
    p = dict.fromkeys(RK.P_NAMES, 0.0)
    p.update(dt=1 / 80000, substeps=4, omega0=40.0, omega_end=0.1, R=0.13, J=25.0, F_b=500.0, m_t=0.5,
             c_t=300.0, k_t=1.78e7, m_n=0.5, c_n=250.0, k_n=6e6, k_c=3.5e7, m_d=3.0, c_d=330.0, k_d=3.6e8,
             kappa=0.115, g=1.0, C_th=1500.0, h_th=15.0, T_amb=20.0, v_e=0.01,
             **RK.friction_slots(law))  # fmt: skip
    pv = np.array([p[k] for k in RK.P_NAMES])
    surf, mut = rng.normal(0, 3e-7, (2, L)), rng.normal(0, 0.02, (2, L))
    drift, out = np.zeros(n), np.zeros((RK.N_OUT, 4 * n), np.float32)
    RK.integrate(pv, 10, surf, mut, np.zeros(L), drift, out)  # compile or load the cache
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        steps = RK.integrate(pv, n, surf, mut, np.zeros(L), drift, out)
        best = min(best, time.process_time() - t0)
    return best / steps * 1e9


def simulate_ns_per_step(law: Friction, repeat: int) -> tuple[float, int]:
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["simulate"]
    model = train_model(cfg["train"], cfg["numerics"]["regularisation_velocity"])
    num = runs.Numerics.from_config(cfg["numerics"])
    y0 = model.equilibrium(30.0, law)
    y0[1] += 1e-3
    p = model.to_array(law)
    SK.integrate(y0, p, 0.01, num.dt_out, num.rtol, num.atol_vector(), num.h_max)
    best, steps = np.inf, 0
    for _ in range(repeat):
        t0 = time.process_time()
        res = SK.integrate(y0, p, 2.0, num.dt_out, num.rtol, num.atol_vector(), num.h_max)
        best, steps = min(best, time.process_time() - t0), int(res[3])
    return best / steps * 1e9, steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    ref_r = ref_s = None
    print("| law | rig kernel [ns/step] | ratio | brake model [ns/step] | ratio | steps (2 s) |")
    print("|---|---|---|---|---|---|")
    for name, values in LAWS.items():
        law = Friction.of(name, values)
        r = rig_ns_per_step(law, args.repeat)
        s, steps = simulate_ns_per_step(law, args.repeat)
        ref_r, ref_s = ref_r or r, ref_s or s
        print(f"| {name} | {r:.0f} | {r / ref_r:.2f} | {s:.0f} | {s / ref_s:.2f} | {steps} |")


if __name__ == "__main__":
    main()
