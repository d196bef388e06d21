#!/usr/bin/env python3
"""Checks every relative link in README.md and docs/**/*.md: the file exists, and an anchor
(#...) names a heading of that file (GitHub's slug rules: lower case, punctuation dropped,
spaces to hyphens)."""
import os, re, subprocess, sys
root = subprocess.check_output(['git', 'rev-parse', '--show-toplevel'], text=True).strip()
files = [f for f in subprocess.check_output(['git', 'ls-files', '--cached', '--others',
         '--exclude-standard', 'README.md', 'docs'], cwd=root, text=True).split() if f.endswith('.md')]
def slugs(path):
    out, seen = set(), {}
    in_code = False
    for line in open(path, encoding='utf-8'):
        if line.startswith('```'): in_code = not in_code
        m = re.match(r'^(#{1,6})\s+(.*?)\s*#*\s*$', line)
        if m and not in_code:
            t = re.sub(r'[`*_]', '', m.group(2)).lower()
            t = re.sub(r'[^\w\- ]', '', t).replace(' ', '-')
            n = seen.get(t, 0); seen[t] = n + 1
            out.add(t if n == 0 else f'{t}-{n}')
    return out
bad = 0
for f in files:
    text = open(os.path.join(root, f), encoding='utf-8').read()
    text = re.sub(r'`[^`\n]*`', '', text)  # links inside code spans are not links
    for target in re.findall(r'\]\(([^)\s]+)\)', text):
        if re.match(r'^[a-z]+:', target): continue
        path, _, anchor = target.partition('#')
        full = os.path.normpath(os.path.join(root, os.path.dirname(f), path)) if path else os.path.join(root, f)
        if not os.path.exists(full):
            print(f'{f}: missing {target}'); bad += 1; continue
        if anchor and full.endswith('.md') and anchor not in slugs(full):
            print(f'{f}: no heading for #{anchor} in {path or f}'); bad += 1
print(f'{len(files)} files, {bad} broken links')
sys.exit(1 if bad else 0)
