#!/usr/bin/env python3
"""Engine-idle vibration on a simulated run, and how the aided solution copes (docs/aiding.md, Known limits).

  idle_vibration.py add RUN.csv TRUTH.csv OUT.csv --rms 0.1 [--where all|stops|start|corners] [--seed 1]
      RUN.csv from `strapdown simulate --format csv`, TRUTH.csv its --truth. Adds to the specific force a
      24.7 Hz tone and broadband noise of RMS --rms m/s^2 per axis (64 % / 36 % of the power), and to the
      rates 0.3 deg/s per m/s^2 of the same: all the time (an engine that runs), at the stops only, in
      the start rest only (t < 10 s) or at the stops after it.
  idle_vibration.py score SOLUTION.csv TRUTH.csv
      Distance travelled (solution vs truth), mean and max horizontal position error, and the share of
      the samples moving faster than 2 cm/s that got a ZUPT (false stops) and of those slower that did.
Standard library only; positions from latitude/longitude on a sphere of the WGS-84 major axis (metres
over a few hundred metres).
"""
import argparse, bisect, csv, math, random


def read_rows(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    rows = list(csv.DictReader(lines))
    return rows, lines


def column(rows, name):
    return [float(r[name]) for r in rows]


def interp(t, ts, vs):
    i = bisect.bisect_left(ts, t)
    if i <= 0:
        return vs[0]
    if i >= len(ts):
        return vs[-1]
    a = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
    return vs[i - 1] + a * (vs[i] - vs[i - 1])


def add(args):
    rows, _ = read_rows(args.run)
    truth, _ = read_rows(args.truth)
    tt, still = column(truth, "time_s"), column(truth, "stationary")
    rng = random.Random(args.seed)
    phase = [rng.uniform(0.0, 2.0 * math.pi) for _ in range(6)]
    tone, broad = math.sqrt(2.0 * 0.64), math.sqrt(0.36)
    with open(args.run) as f:
        comments = [l for l in f if l.startswith("#")]
    with open(args.out, "w") as f:
        f.writelines(comments)
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), lineterminator="\n")
        w.writeheader()
        for r in rows:
            t = float(r["time_s"])
            at_stop = interp(t, tt, still) > 0.5
            on = {"all": True, "stops": at_stop, "start": at_stop and t < 10.0, "corners": at_stop and t >= 10.0}[args.where]
            if on:
                for i, axis in enumerate("xyz"):
                    a = args.rms * (tone * math.sin(2 * math.pi * 24.7 * t + phase[i]) + broad * rng.gauss(0, 1))
                    g = math.radians(0.3 * args.rms) * (tone * math.sin(2 * math.pi * 24.7 * t + phase[3 + i]) + broad * rng.gauss(0, 1))
                    r["accel_%s_m_s2" % axis] = repr(float(r["accel_%s_m_s2" % axis]) + a)
                    r["gyro_%s_rad_s" % axis] = repr(float(r["gyro_%s_rad_s" % axis]) + g)
            w.writerow(r)


def score(args):
    sol, _ = read_rows(args.solution)
    truth, _ = read_rows(args.truth)
    R = 6378137.0

    def ne(rows):
        lat, lon = [math.radians(v) for v in column(rows, "lat_deg")], [math.radians(v) for v in column(rows, "lon_deg")]
        return [(a - lat[0]) * R for a in lat], [(b - lon[0]) * R * math.cos(lat[0]) for b in lon]

    ts, tt = column(sol, "time_s"), column(truth, "time_s")
    (sn, se), (tn, te) = ne(sol), ne(truth)
    tspeed = [math.hypot(n, e) for n, e in zip(column(truth, "vel_n_m_s"), column(truth, "vel_e_m_s"))]
    sspeed = [math.hypot(n, e) for n, e in zip(column(sol, "vel_n_m_s"), column(sol, "vel_e_m_s"))]
    dist = lambda t, v: sum(v[k] * (t[k] - t[k - 1]) for k in range(1, len(t)))
    err = [math.hypot(sn[k] - interp(ts[k], tt, tn), se[k] - interp(ts[k], tt, te)) for k in range(len(ts))]
    zupt = column(sol, "zupt")
    moving = [interp(t, tt, tspeed) > 0.02 for t in ts]
    n_mov = max(1, sum(moving))
    false_stops = sum(1 for z, m in zip(zupt, moving) if z and m) / n_mov
    stops = sum(1 for z, m in zip(zupt, moving) if z and not m) / max(1, len(ts) - sum(moving))
    print("distance %.1f m (truth %.1f m); position error mean %.2f m, max %.2f m; ZUPT on %.1f %% of the samples "
          "faster than 2 cm/s, on %.0f %% of the slower" % (dist(ts, sspeed), dist(tt, tspeed), sum(err) / len(err),
                                                          max(err), 100 * false_stops, 100 * stops))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("add")
    a.add_argument("run"), a.add_argument("truth"), a.add_argument("out")
    a.add_argument("--rms", type=float, required=True)
    a.add_argument("--where", choices=["all", "stops", "start", "corners"], default="all")
    a.add_argument("--seed", type=int, default=1)
    s = sub.add_parser("score")
    s.add_argument("solution"), s.add_argument("truth")
    args = p.parse_args()
    add(args) if args.cmd == "add" else score(args)


if __name__ == "__main__":
    main()
