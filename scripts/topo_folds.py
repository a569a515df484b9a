"""The fold table of scripts/topo-folds: per variant and area, the expert's protocol ceiling on the
built map against the area's own map and its success within that ceiling; then, holding each area
out, the variant best on the mean score of the others and its held-out figures.

Score of a variant on an area, in points: (ceiling on the built map - ceiling on the own map)
+ min(success within the ceiling - 98, 0). The issue's targets are a ceiling within 3 points of
the own map's and at least 98% within it."""

import json
import os
import sys


def figures(root, variant, area):
    def summary(which):
        path = os.path.join(root, variant, area, "expert-" + which, "report.json")
        with open(path) as f:
            return json.load(f)["summary"]

    built, own = summary("built"), summary("authors")
    return {
        "ceiling": 100 * built["protocol_ceiling"],
        "own": 100 * own["protocol_ceiling"],
        "within": 100 * built["success_within_ceiling"],
        "success": 100 * built["success_rate"],
    }


def score(f):
    return (f["ceiling"] - f["own"]) + min(f["within"] - 98.0, 0.0)


def met(f):
    return f["ceiling"] >= f["own"] - 3.0 and f["within"] >= 98.0


def main():
    root, variants = sys.argv[1], sys.argv[2:]

    def done(v, a):
        return all(
            os.path.exists(os.path.join(root, v, a, "expert-" + m, "report.json"))
            for m in ("built", "authors")
        )

    listed = sorted(
        d
        for d in os.listdir(os.path.join(root, variants[0]))
        if os.path.isdir(os.path.join(root, variants[0], d))
    )
    areas = [a for a in listed if all(done(v, a) for v in variants)]
    for a in listed:
        if a not in areas:
            print("left out (not run for every variant): %s" % a)
    fig = {(v, a): figures(root, v, a) for v in variants for a in areas}
    print("| variant | area | ceiling built / own | within ceiling | success | score | targets |")
    print("| --- | --- | ---: | ---: | ---: | ---: | --- |")
    for v in variants:
        for a in areas:
            f = fig[(v, a)]
            print(
                "| %s | %s | %.0f / %.0f | %.1f%% | %.0f%% | %+.1f | %s |"
                % (
                    v,
                    a,
                    f["ceiling"],
                    f["own"],
                    f["within"],
                    f["success"],
                    score(f),
                    "met" if met(f) else "missed",
                )
            )
    print()
    print(
        "| held out | chosen on the others (mean score) | held-out ceiling built / own | "
        "held-out within ceiling | targets |"
    )
    print("| --- | --- | ---: | ---: | --- |")
    for held in areas:
        rest = [a for a in areas if a != held]
        means = {v: sum(score(fig[(v, a)]) for a in rest) / len(rest) for v in variants}
        best = max(variants, key=lambda v: (means[v], -variants.index(v)))
        f = fig[(best, held)]
        print(
            "| %s | %s (%+.1f) | %.0f / %.0f | %.1f%% | %s |"
            % (
                held,
                best,
                means[best],
                f["ceiling"],
                f["own"],
                f["within"],
                "met" if met(f) else "missed",
            )
        )
    means = {v: sum(score(fig[(v, a)]) for a in areas) / len(areas) for v in variants}
    print()
    print("mean score over the areas: " + ", ".join("%s %+.1f" % (v, means[v]) for v in variants))


if __name__ == "__main__":
    main()
