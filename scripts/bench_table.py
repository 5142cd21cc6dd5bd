#!/usr/bin/env python3
"""Prints a Google Benchmark JSON as a table: ns per item (sample, or one solve) and the ratio to the
baseline; with repetitions, each benchmark's fastest one. Reports only; never fails on a slower number."""
import json
import os
import sys


def per_item_ns(b):
    if "items_per_second" in b and b["items_per_second"] > 0:
        return 1e9 / b["items_per_second"]
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
    return b["real_time"] * scale


def load(path):
    """name -> the fastest repetition of that benchmark (the aggregates are skipped)."""
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration":
            continue
        name = b.get("run_name", b["name"])
        if name not in out or per_item_ns(b) < per_item_ns(out[name]):
            out[name] = b
    return out


def main():
    latest, base = load(sys.argv[1]), load(sys.argv[2]) if len(sys.argv) > 2 else {}
    unit = lambda b: "ns/sample" if "items_per_second" in b else "ns/call"
    print(f"{'benchmark':<58} {'ns/item':>12} {'unit':>10} {'baseline':>12} {'ratio':>7}")
    for name, b in latest.items():
        ns = per_item_ns(b)
        ref = per_item_ns(base[name]) if name in base else None
        ratio = f"{ns / ref:7.2f}" if ref else "    new"
        reftxt = f"{ref:12.1f}" if ref else f"{'-':>12}"
        print(f"{name:<58} {ns:12.1f} {unit(b):>10} {reftxt} {ratio}")
    print(f"{len(latest)} benchmarks; ratio = latest / baseline (results/bench/baseline.json)")


if __name__ == "__main__":
    main()
