# calstudy — one dense stability map (issue 12): 1000 × 1000 = 10⁶ grid points, the both_driving
# map of config/config.yaml at 14 × 20 times its resolution. Give it after the study's config
# (mappings are merged, lists replaced):
#   snakemake -j2 reports/stability_map_dense_map.png --configfile config/ci.yaml config/dense_map.yaml
# scripts/bench_dense_map.py runs that in a scratch clone and prints its wall time and peak memory.
sweeps:
  dense_map:
    model: two-roller
    description: >-
      The both_driving map (both rollers drive the paper; ω1 tuned through ω2, against the bearing
      damping) on a 1000 × 1000 grid: the linear stage on a dense map.
    parameters: {slip1: 0.01}
    chunks: 2                       # one linear_chunk job per core of a 2-core machine (raise it on a cluster)
    axes:
      - {name: omega1_scale, keys: [omega1], relative: true, long_name: "upper roller frequency ω1/ω1,0", units: "1",
         spacing: linear, start: 1.6, stop: 1.95, num: 1000}
      - {name: d_scale, keys: [d1x, d1y, d2x, d2y], relative: true, long_name: "bearing damping d/d0", units: "1",
         spacing: log, start: 1.0e-4, stop: 10.0, num: 1000}

figures:   # a list is replaced, not merged: the study's maps and this one
  stability_maps: [damping_bedding, frequency_ratio_damping, both_driving, stick_soft_paper, dense_map]
