"""Benchmark of the clamp-force (runout) forcing of paper A's model (docs/brake-model.md section 8).

Times :func:`brakefiv.simulate.forcing.runout_response` per call (CPU time of the process,
robust to a busy machine; minimum over repeats) for the rig configuration of
``config/config.yaml`` (``simulate.rig``, geometry of the ``paper`` campaign's rig: r = 0.13 m,
wheel radius 0.46 m, 2 pads, 500 N) at the recommended settings (numerics of
``simulate.numerics``; discard 0.3 s; duration = discard + max(0.5 s, 2 forcing periods)), and
tabulates the simulated ripple against the quasi-static ripple A and the linear-model
prediction over the forcing frequency. The friction laws are the campaign's configured
Table-1-like laws (inputs, not results). Writes ``benchmarks/out/bench_forcing.json``.

Run: .venv/bin/python benchmarks/bench_forcing.py
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import yaml

from brakefiv.simulate import forcing, runs
from brakefiv.simulate.model import rig_model

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
SIM = CFG["simulate"]
CAMP = CFG["campaigns"]["paper"]
ATTRS = {
    "friction_radius": CAMP["rig"]["friction_radius"],
    "wheel_radius": CAMP["rig"]["wheel_radius"],
    "pads": CAMP["rig"]["pads"],
    "nominal_normal_force": CAMP["stops"]["normal_force"],
}
LAWS = {str(t["ambient"]): t["friction"] for t in CAMP["temperatures"]}
DISCARD = 0.3
AMPLITUDE = 0.05


def duration(speed_kmh: float, order: int) -> float:
    """Recommended run length [s]: discard + max(0.5 s, two forcing periods)."""
    f = order * speed_kmh / 3.6 / ATTRS["wheel_radius"] / (2 * math.pi)
    return DISCARD + max(0.5, 2.0 / f)


def timed(model, law, speed, order, amp=AMPLITUDE, repeat=3):
    best, res = math.inf, None
    for _ in range(repeat):
        t0 = time.process_time()
        res = forcing.runout_response(model, law, speed, order, amp, NUM, duration(speed, order), DISCARD)
        best = min(best, time.process_time() - t0)
    return best, res


NUM = runs.Numerics.from_config(SIM["numerics"])


def main() -> None:
    rig = rig_model(SIM["rig"], ATTRS)
    forcing.runout_response(rig, LAWS["20"], 30.0, 2, AMPLITUDE, NUM, 0.8, DISCARD)  # compile/warm up
    f0 = math.sqrt(rig.torsional_stiffness / rig.disc_inertia) / (2 * math.pi)
    rows = []
    for temp, law in LAWS.items():
        for speed in (8.0, 30.0, 50.0, 70.0):
            for order in (1, 2, 4, 8, 9):
                cpu, r = timed(rig, law, speed, order)
                rows.append(
                    {
                        "temperature": temp,
                        "speed_kmh": speed,
                        "order": order,
                        "frequency_hz": r["frequency"],
                        "duration_s": duration(speed, order),
                        "cpu_s": cpu,
                        "torque_ripple_over_A": r["torque_ripple"] / AMPLITUDE,
                        "power_ripple_over_A": r["power_ripple"] / AMPLITUDE,
                        "shaft_torque_ripple_over_A": r["shaft_torque_ripple"] / AMPLITUDE,
                        "pad_acc_over_quasi_static": r["pad_acceleration_amplitude"]
                        / r["quasi_static_pad_acceleration"],
                        "pad_acc_m_s2": r["pad_acceleration_amplitude"],
                        "torque_vs_linear": r["torque_ripple"] / r["linear_torque_ripple"] - 1.0,
                        "shaft_vs_linear": r["shaft_torque_ripple"] / r["linear_shaft_torque_ripple"] - 1.0,
                        "growth_rate": r["growth_rate"],
                        "steps": r["steps"],
                    }
                )
    # near the disc-shaft torsion mode at 8 km/h (high orders put n f_rot at 50-80 Hz)
    resonance = []
    for temp, law in LAWS.items():
        for order in (65, 75, 80, 83, 84, 85, 88, 95, 105):
            cpu, r = timed(rig, law, 8.0, order, amp=0.02, repeat=1)
            resonance.append(
                {
                    "temperature": temp,
                    "order": order,
                    "frequency_hz": r["frequency"],
                    "cpu_s": cpu,
                    "torque_ripple_over_A": r["torque_ripple"] / 0.02,
                    "linear_torque_ripple_over_A": r["linear_torque_ripple"] / 0.02,
                    "power_ripple_over_A": r["power_ripple"] / 0.02,
                    "shaft_torque_ripple_over_A": r["shaft_torque_ripple"] / 0.02,
                    "linear_shaft_torque_ripple_over_A": r["linear_shaft_torque_ripple"] / 0.02,
                }
            )
    cpus = [x["cpu_s"] for x in rows]
    summary = {
        "torsion_mode_hz": f0,
        "pad_mode_hz": math.sqrt(rig.pad_stiffness / rig.pad_mass) / (2 * math.pi),
        "calls": len(rows),
        "cpu_per_call_mean_s": sum(cpus) / len(cpus),
        "cpu_per_call_max_s": max(cpus),
        "rows": rows,
        "resonance_8kmh": resonance,
    }
    out = REPO / "benchmarks" / "out"
    out.mkdir(parents=True, exist_ok=True)
    (out / "bench_forcing.json").write_text(json.dumps(summary, indent=1))
    print(f"torsion mode {f0:.2f} Hz, pad mode {summary['pad_mode_hz']:.0f} Hz")
    print(
        f"{len(rows)} calls: CPU per call mean {summary['cpu_per_call_mean_s'] * 1e3:.1f} ms, "
        f"max {summary['cpu_per_call_max_s'] * 1e3:.1f} ms"
    )
    hdr = "T    v  n   f[Hz]  cpu[ms]  T/A     P/A     S/A     acc/qs  acc[m/s2]  dT_lin   gr[1/s]"
    print(hdr)
    for x in rows:
        print(
            f"{x['temperature']:>3} {x['speed_kmh']:3.0f} {x['order']:2d} {x['frequency_hz']:7.2f} "
            f"{x['cpu_s'] * 1e3:7.1f}  {x['torque_ripple_over_A']:.4f}  {x['power_ripple_over_A']:.4f}  "
            f"{x['shaft_torque_ripple_over_A']:.4f}  {x['pad_acc_over_quasi_static']:.4f}  "
            f"{x['pad_acc_m_s2']:.3g}  {x['torque_vs_linear']:+.1e}  {x['growth_rate']:.2f}"
        )
    print("8 km/h near the torsion mode (A = 0.02): T/A (linear), P/A, S/A (linear)")
    for x in resonance:
        print(
            f"{x['temperature']:>3} n={x['order']:3d} {x['frequency_hz']:6.2f} Hz  "
            f"{x['torque_ripple_over_A']:.3f} ({x['linear_torque_ripple_over_A']:.3f})  "
            f"{x['power_ripple_over_A']:.3f}  {x['shaft_torque_ripple_over_A']:.2f} "
            f"({x['linear_shaft_torque_ripple_over_A']:.2f})  cpu {x['cpu_s'] * 1e3:.1f} ms"
        )


if __name__ == "__main__":
    main()
