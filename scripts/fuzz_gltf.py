#!/usr/bin/env python3
"""Mutation fuzzing of `gloam render` on glTF files (docs/robustness.md).

  scripts/fuzz_gltf.py --mode json|bin|image --cases N [--seed S] [--gloam PATH] SCENE.gltf...

Each case copies one scene's folder to a temporary directory, mutates it and renders it at
64x36 with one llvmpipe thread:
  json   1-6 edits of the .gltf: a number set to an extreme (0, -1, 2^31 - 1, 2^32 + 5, 1e30,
         ...), a key or array element deleted, or a value replaced by one of another type;
  bin    1-20 aligned 4-byte words of a .bin set to NaN, +-Inf, 0xFFFFFFFF, 0x7FFFFFFF, 0 or a
         denormal, or the file truncated (15 % of cases);
  image  the same edits applied to a .png or .jpg.
A case passes when gloam exits 0 (rendered) or 2 (a refused input, with its message) within
120 s; anything else (a signal, another exit status, a timeout) is reported as BAD and its
folder kept. Exit status: the number of BAD cases, capped at 100.
"""
import argparse, json, os, random, shutil, subprocess, sys, tempfile

EXTREMES = [0, -1, 1, 2**31 - 1, 2**32 + 5, -2**31, 1e30, -1e30, 3.5, 65535, 4294967295, 7,
            100000000]
WORDS = [b'\x00\x00\xc0\x7f', b'\x00\x00\x80\x7f', b'\x00\x00\x80\xff', b'\xff\xff\xff\xff',
         b'\xff\xff\xff\x7f', b'\x00\x00\x00\x00', b'\x00\x00\x80\x00']


def paths(o, p=()):
    if isinstance(o, dict):
        for k, v in o.items():
            yield from paths(v, p + (k,))
    elif isinstance(o, list):
        for i, v in enumerate(o):
            yield from paths(v, p + (i,))
    else:
        yield p


def mutate_json(rng, path):
    j = json.load(open(path))
    leaves = [p for p in paths(j) if p and p[0] != 'asset']
    edits = []
    for _ in range(rng.randint(1, 6)):
        if not leaves:
            break
        p = rng.choice(leaves)
        o = j
        try:
            for k in p[:-1]:
                o = o[k]
            r = rng.random()
            if r < 0.6:
                o[p[-1]] = rng.choice(EXTREMES)
            elif r < 0.8:
                o.pop(p[-1])
            else:
                o[p[-1]] = rng.choice(['x', None, [], {}, True])
            edits.append(p)
        except (KeyError, IndexError, TypeError):
            pass  # an earlier edit removed the path
    json.dump(j, open(path, 'w'))
    return edits


def mutate_bytes(rng, path):
    data = bytearray(open(path, 'rb').read())
    if rng.random() < 0.15 and len(data) > 8:
        data = data[:rng.randrange(len(data))]
        edits = [('truncate', len(data))]
    else:
        edits = []
        for _ in range(rng.randint(1, 20)):
            off = rng.randrange(0, max(1, len(data) - 4)) & ~3
            data[off:off + 4] = rng.choice(WORDS)
            edits.append(off)
    open(path, 'wb').write(data)
    return edits


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--mode', choices=['json', 'bin', 'image'], required=True)
    ap.add_argument('--cases', type=int, default=100)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--gloam', default='build/ci/samples/gloam/gloam')
    ap.add_argument('scenes', nargs='+')
    a = ap.parse_args()
    rng = random.Random(a.seed)
    suffix = {'bin': ('.bin',), 'image': ('.png', '.jpg', '.jpeg')}.get(a.mode)
    work = tempfile.mkdtemp(prefix='gloam_fuzz_')
    bad = 0
    env = dict(os.environ, LP_NUM_THREADS='1')
    for i in range(a.cases):
        scene = rng.choice(a.scenes)
        case = os.path.join(work, 'case%d' % i)
        shutil.copytree(os.path.dirname(os.path.abspath(scene)), case)
        target = os.path.join(case, os.path.basename(scene))
        if a.mode == 'json':
            edits = mutate_json(rng, target)
        else:
            files = sorted(f for f in os.listdir(case) if f.lower().endswith(suffix))
            edits = mutate_bytes(rng, os.path.join(case, rng.choice(files))) if files else []
        cmd = [a.gloam, 'render', '--scene', target, '--width', '64', '--height', '36',
               '--out', os.path.join(case, 'o.exr'), '--png', os.path.join(case, 'o.png')]
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
            rc, last = r.returncode, (r.stderr.strip().splitlines() or [''])[-1][:160]
        except subprocess.TimeoutExpired:
            rc, last = 'timeout', ''
        ok = rc in (0, 2)
        bad += not ok
        print('%d %s %s%s %s %s' % (i, os.path.basename(scene), rc, '' if ok else ' BAD',
                                    edits[:4], last), flush=True)
        if ok:
            shutil.rmtree(case)
    print('%d cases, %d bad%s' % (a.cases, bad, ' (kept under %s)' % work if bad else ''))
    if not bad:
        shutil.rmtree(work)
    sys.exit(min(bad, 100))


if __name__ == '__main__':
    main()
