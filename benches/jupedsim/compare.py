"""fbs's crowd job against JuPedSim's Social Force Model, side by side on one core (issue 14).

The corridor is 83.5 m x 3.5 m at 1 ped/m^2 (292 pedestrians), 8 runs of 80 s (20 s warm-up
+ 60 s), as `corridor.fbs` next to this file says. The figure compared is pedestrian-seconds
simulated per second of wall-clock time, on one thread each:

- fbs: `fbs run corridor.fbs --threads 1`, i.e. the whole crowd job (Social Force steps of
  crowd-model.md, footsteps, the structure's response and the report), 8 realisations on a
  ring of the deck's length, so the density stays 1 ped/m^2 throughout;
- JuPedSim 1.4.2: `SocialForceModel` with its default parameters (desired speeds drawn from
  the same normal(1.34, 0.26) m/s), its default step of 0.01 s, on the same corridor; a
  pedestrian who reaches the exit at the far end re-enters at the near end, so the density
  stays 1 ped/m^2 there too. Only the simulation is timed, not the set-up.

Run from the repository's top:

    python3 -m venv /tmp/jps && /tmp/jps/bin/pip install jupedsim==1.4.2
    cargo build --release
    /tmp/jps/bin/python benches/jupedsim/compare.py
"""

import json
import pathlib
import random
import subprocess
import sys
import tempfile
import time

import jupedsim as jps

LENGTH, WIDTH, DENSITY = 83.5, 3.5, 1.0
RUNS, SIMULATED = 8, 80.0
HERE = pathlib.Path(__file__).resolve().parent
FBS = HERE.parent.parent / "target" / "release" / "fbs"


def speed(rng: random.Random) -> float:
    """A desired speed from fbs's normal(1.34 m/s, 0.26 m/s), kept within 0.5-2.2 m/s."""
    while True:
        v = rng.gauss(1.34, 0.26)
        if 0.5 <= v <= 2.2:
            return v


def free_spot(sim, rng: random.Random, x_range: tuple[float, float]):
    """A position in x_range at least 0.6 m from every pedestrian, or None after 50 tries
    (JuPedSim's SFM pushes a pedestrian placed on top of another through the wall)."""
    for _ in range(50):
        p = (rng.uniform(*x_range), rng.uniform(0.35, WIDTH - 0.35))
        if not list(sim.agents_in_range(p, 0.6)):
            return p
    return None


def jupedsim_run(seed: int) -> float:
    """Wall-clock seconds JuPedSim takes to simulate one run."""
    rng = random.Random(seed)
    corridor = [(0.0, 0.0), (LENGTH, 0.0), (LENGTH, WIDTH), (0.0, WIDTH)]
    sim = jps.Simulation(model=jps.SocialForceModel(), geometry=corridor, dt=0.01)
    exit_id = sim.add_exit_stage([(LENGTH - 0.5, 0.0), (LENGTH, 0.0), (LENGTH, WIDTH), (LENGTH - 0.5, WIDTH)])
    journey = sim.add_journey(jps.JourneyDescription([exit_id]))
    count = round(DENSITY * LENGTH * WIDTH)

    def add(x_range):
        position = free_spot(sim, rng, x_range)
        if position is None:
            return  # the entrance is full: tried again 10 steps later
        sim.add_agent(
            jps.SocialForceModelAgentParameters(
                position=position,
                orientation=(1.0, 0.0),
                journey_id=journey,
                stage_id=exit_id,
                desired_speed=speed(rng),
            )
        )

    for _ in range(count):
        add((0.35, LENGTH - 1.0))
    steps = round(SIMULATED / sim.delta_time())
    start = time.perf_counter()
    for step in range(steps):
        sim.iterate()
        if step % 10 == 9:
            for _ in range(count - sim.agent_count()):
                add((0.35, 2.5))
    return time.perf_counter() - start


def fbs_runs() -> float:
    """Wall-clock seconds of `fbs run corridor.fbs --threads 1` (all 8 realisations)."""
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        subprocess.run(
            [FBS, "run", HERE / "corridor.fbs", "--threads", "1", "--format", "json", "--out", out],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        seconds = time.perf_counter() - start
        report = json.loads(next(pathlib.Path(out).glob("*.json")).read_text())
    return seconds, report


def main() -> None:
    if not FBS.exists():
        sys.exit(f"{FBS} is missing: run `cargo build --release` first")
    count = round(DENSITY * LENGTH * WIDTH)
    ped_seconds = count * SIMULATED * RUNS
    fbs_seconds, _ = fbs_runs()
    jps_seconds = sum(jupedsim_run(seed) for seed in range(RUNS))
    fbs_rate, jps_rate = ped_seconds / fbs_seconds, ped_seconds / jps_seconds
    print(f"corridor {LENGTH} m x {WIDTH} m, {count} pedestrians, {RUNS} runs of {SIMULATED:.0f} s, one thread")
    print(f"fbs {fbs_seconds:8.2f} s  {fbs_rate:10.0f} pedestrian-seconds per second")
    print(f"JuPedSim {jupedsim_version()} SFM {jps_seconds:8.2f} s  {jps_rate:10.0f} pedestrian-seconds per second")
    print(f"fbs / JuPedSim: {fbs_rate / jps_rate:.1f}x")


def jupedsim_version() -> str:
    return jps.__version__


if __name__ == "__main__":
    main()
