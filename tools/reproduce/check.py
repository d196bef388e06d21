#!/usr/bin/env python3
"""Compares the metrics.json of reproduce.sh's runs with tools/reproduce/expected.tsv and prints
the results table (markdown). Exit 1 when a value lies outside its tolerance, 2 on bad input.
Usage: check.py EXPECTED_TSV RUNS_DIR   (RUNS_DIR/<scenario>/metrics.json)"""
import csv, json, math, os, sys

def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    expected_path, runs = sys.argv[1], sys.argv[2]
    rows = [r for r in csv.reader(open(expected_path, encoding='utf-8'), delimiter='\t')
            if r and not r[0].startswith('#')]
    metrics = {}
    failures = 0
    print('| scenario | quantity | paper | expected | measured | verdict |')
    print('|---|---|---|---|---|---|')
    for row in rows:
        if len(row) != 6:
            print(f'check.py: {expected_path}: expected 6 tab-separated columns, found {len(row)}: {row}',
                  file=sys.stderr)
            return 2
        scenario, key, paper, value, tolerance, meaning = row
        if scenario not in metrics:
            path = os.path.join(runs, scenario, 'metrics.json')
            try:
                metrics[scenario] = json.load(open(path, encoding='utf-8'))
            except (OSError, ValueError) as e:
                print(f'check.py: cannot read {path}: {e}', file=sys.stderr)
                return 2
        measured = metrics[scenario].get(key)
        ok = isinstance(measured, (int, float)) and not isinstance(measured, bool) and \
            math.isfinite(measured) and abs(measured - float(value)) <= float(tolerance)
        failures += 0 if ok else 1
        shown = f'{measured:.6g}' if isinstance(measured, (int, float)) else str(measured)
        bound = value if float(tolerance) == 0 else f'{value} ± {tolerance}'
        cell = lambda text: text.replace('|', '\\|')  # a cell's own bars are not column breaks
        print(f'| {scenario} | `{key}`: {cell(meaning)} | {cell(paper)} | {bound} | {shown} | '
              f'{"ok" if ok else "**OUT OF TOLERANCE**"} |')
    print(f'\n{len(rows) - failures} of {len(rows)} within tolerance.')
    return 1 if failures else 0

if __name__ == '__main__':
    sys.exit(main())
