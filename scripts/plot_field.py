#!/usr/bin/python3
"""Draws undulate's field.csv with undulate.plot.field_figure: each row of the connection as a
vector field (A_x1, A_x2), (A_y1, A_y2), (A_theta1, A_theta2), titled with its curl share from
field.json when there is one, and the height functions H_x, H_y, H_theta, with a gait loop on
top when one is given.

Usage: /usr/bin/python3 scripts/plot_field.py DIR [LOOP.csv]   ->  DIR/field.png
"""
import json
import os
import sys
from types import SimpleNamespace

from plot_common import np, plot, read_table  # exits with one line when matplotlib is missing


def main():
    folder = sys.argv[1]
    names, table = read_table(os.path.join(folder, "field.csv"))
    column = {name: table[:, i] for i, name in enumerate(names)}
    r1, r2 = np.unique(column["r1"]), np.unique(column["r2"])
    grid = lambda name: column[name].reshape(len(r2), len(r1)).T  # noqa: E731 (r1 fastest)
    rows = ["x", "y", "theta"]
    summary = {}
    if os.path.exists(os.path.join(folder, "field.json")):
        with open(os.path.join(folder, "field.json")) as handle:
            summary = json.load(handle)
    # The fields of undulate.Field that the figure uses, from the result files.
    field = SimpleNamespace(
        r1=r1, r2=r2, summary=summary,
        connection=np.stack([np.stack([grid("A_%s1" % row), grid("A_%s2" % row)], axis=-1)
                             for row in rows], axis=2),
        height=np.stack([grid("H_" + row) for row in rows], axis=-1))
    loop = None
    if len(sys.argv) > 2:
        loop_names, loop_table = read_table(sys.argv[2])
        loop = loop_table[:, [loop_names.index("r1"), loop_names.index("r2")]]
    plot.field_figure(field, folder, loop)


if __name__ == "__main__":
    try:
        main()
    except Exception as error:  # one line for undulate's message, not a traceback
        sys.exit("%s: %s: %s" % (os.path.basename(sys.argv[0]), type(error).__name__, error))
