#!/usr/bin/python3
"""Writes a "real camera" copy of a ladder folder (issue #10, item 7): each skier's scenario as it is,
plus what a real clip has, and the ladder tracked as a user of a real clip would track it.

  /usr/bin/python3 tools/make_realistic.py scenarios/paper scenarios/realistic/paper

The conditions (REAL_CAMERA below; scenarios/README.md defines each key): shading (`lighting`), a
plainer suit (texture contrast 20 grey with 6 cm features, against 40 and 3 cm), optical blur 0.7 px,
motion blur of 8 poses over half the frame interval, read noise 3 grey plus shot noise at 20 e-/grey,
JPEG at quality 75, arms swinging once a turn, and a hand fit off by a Gaussian 3 deg on every
rotation and 2 cm on each pelvis coordinate. The ladder gets `tracker: {refine_hand_fit: true,
brightness: true}`: the hand fit refined against frame 0's silhouette (what `skiskill fit` does) and
brightness compensated per part.

The source folder must hold one ladder (`ladder.yaml`) whose skiers are scenario files in the same
folder, none of which sets a key the conditions set (refused, naming the file and the key). The
destination must not exist, or hold only what this script wrote there before (every file starts
with its header line).
"""
import argparse
import os
import re
import sys

HEADER = '# Written by tools/make_realistic.py from {source}: edit that file, then rerun the script.\n'

# Appended to every skier's scenario: top-level keys, so a scenario must not have them already.
REAL_CAMERA = """\
# The real camera (tools/make_realistic.py):
arms: moving
render:
  lighting: true
  texture: {contrast_grey: 20, feature_size_m: 0.06}
degrade: {blur_sigma_px: 0.7, motion_blur_samples: 8, shutter_fraction: 0.5, noise_sigma_grey: 3,
          poisson_gain: 20, jpeg_quality: 75}
init_error: {sigma_rad: 0.0524, sigma_m: 0.02}
"""
REAL_CAMERA_KEYS = ['arms', 'render', 'degrade', 'init_error']
TRACKER = 'tracker: {refine_hand_fit: true, brightness: true}\n'


def fail(message):
    print('make_realistic.py: ' + message, file=sys.stderr)
    sys.exit(2)


def top_level_keys(text):
    return [m.group(1) for m in re.finditer(r'^([A-Za-z_][A-Za-z0-9_]*)\s*:', text, re.M)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('source', help='ladder folder (holds ladder.yaml and its scenarios)')
    parser.add_argument('dest', help='folder to write')
    args = parser.parse_args()
    ladder_path = os.path.join(args.source, 'ladder.yaml')
    if not os.path.isfile(ladder_path):
        fail(f'{ladder_path}: no such file (the source must be a ladder folder)')
    ladder = open(ladder_path).read()
    if 'tracker' in top_level_keys(ladder):
        fail(f'{ladder_path}: has a tracker: block already')
    scenarios = re.findall(r'scenario:\s*([^,}\s]+)', ladder)
    if not scenarios or re.search(r'^\s*-?\s*\{?[^#]*\b(trajectory|body):', ladder, re.M):
        fail(f'{ladder_path}: every skier must be a scenario (no trajectory:, no body:)')
    for name in scenarios:
        if '/' in name:
            fail(f'{ladder_path}: skier scenario {name} is not in the ladder\'s folder')
    if os.path.exists(args.dest):
        for name in os.listdir(args.dest):
            path = os.path.join(args.dest, name)
            if not (os.path.isfile(path) and open(path).readline().startswith(HEADER.split('{')[0])):
                fail(f'{path}: not written by this script; choose another destination')
    outputs = {}
    for name in scenarios:
        path = os.path.join(args.source, name)
        if not os.path.isfile(path):
            fail(f'{ladder_path}: skier scenario {path}: no such file')
        text = open(path).read()
        clash = [k for k in top_level_keys(text) if k in REAL_CAMERA_KEYS]
        if clash:
            fail(f'{path}: sets {clash[0]}:, which the real camera sets')
        outputs[name] = HEADER.format(source=path) + text.rstrip('\n') + '\n' + REAL_CAMERA
    ladder = re.sub(r'^name:\s*(\S+)', r'name: \1-realistic', ladder, count=1, flags=re.M)
    outputs['ladder.yaml'] = (HEADER.format(source=ladder_path) + ladder.rstrip('\n') + '\n' +
                              '# Tracked as a real clip would be (tools/make_realistic.py):\n' +
                              TRACKER)
    os.makedirs(args.dest, exist_ok=True)
    for name, text in outputs.items():
        with open(os.path.join(args.dest, name), 'w') as f:
            f.write(text)
    print(f'{args.dest}: {len(outputs) - 1} skiers and ladder.yaml')


if __name__ == '__main__':
    main()
