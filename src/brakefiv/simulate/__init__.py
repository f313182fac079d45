"""Paper A brake dynamics (Wang et al. 2026, sec. 4): the 3-DOF pad/disc/wheelset model
with Stribeck disc-pad friction and piecewise wheel-rail adhesion, its compiled
integrator, linear stability, temperature sweeps and the paper-claim table."""
