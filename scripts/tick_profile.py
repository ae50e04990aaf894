#!/usr/bin/env python3
"""Instructions per function in single controller ticks of a bench image.

Runs a bench image (build/arm-m4f/slosh_bench*.elf) under QEMU with
-icount shift=0 and the execution trace (-d in_asm,exec,nochain) streamed
through a FIFO, attributes every executed translation block's instructions to
the function it lies in, and prints, for each requested tick of the image's
first part (the full tick over the line scenario), the instructions per
function (exclusive: a callee's instructions count for the callee) and the
mean per tick over the ticks seen. The totals agree with the image's own
SysTick counts to within its reading overhead (tens of instructions).

usage: tick_profile.py ELF [TICK,TICK,...] [--ticks N] [--top K]
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

BLOCK = re.compile(r'0x([0-9a-f]{8}):')
TRACE = re.compile(r'\[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\]\s*(\S*)')


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('elf')
    ap.add_argument('ticks', nargs='?', default='0', help='comma-separated tick indices to break down (default 0)')
    ap.add_argument('--ticks', dest='count', type=int, default=2000, help='ticks to follow for the mean (default 2000)')
    ap.add_argument('--top', type=int, default=30, help='functions listed per tick (default 30)')
    ap.add_argument('--qemu', default='qemu-system-arm')
    a = ap.parse_args()
    try:
        want = [int(x) for x in a.ticks.split(',') if x != '']
    except ValueError:
        print('tick_profile: ticks must be comma-separated integers', file=sys.stderr)
        return 2
    if not os.path.isfile(a.elf) or a.count < 1 or a.top < 1 or any(k < 0 or k >= a.count for k in want):
        print('tick_profile: need an existing ELF, --ticks >= 1, --top >= 1 and ticks below --ticks', file=sys.stderr)
        return 2
    fixed = 'q31' in os.path.basename(a.elf)
    entry = 'slosh_ctrl_q31_step' if fixed else 'slosh_ctrl_step'
    tmp = tempfile.mkdtemp(prefix='tick_profile.')
    fifo = os.path.join(tmp, 'trace')
    os.mkfifo(fifo)
    qemu = subprocess.Popen([a.qemu, '-M', 'mps2-an386', '-nographic', '-monitor', 'none', '-semihosting-config',
                             'enable=on,target=native', '-icount', 'shift=0,sleep=off', '-d', 'in_asm,exec,nochain',
                             '-D', fifo, '-kernel', a.elf], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    size = {}
    hist = {k: collections.Counter() for k in want}
    mean = collections.Counter()
    cur, cnt, tick, intick = None, 0, -1, False
    try:
        with open(fifo, errors='replace') as f:
            for line in f:
                if line.startswith('IN:'):
                    cur, cnt = None, 0
                    continue
                m = BLOCK.match(line)
                if m:  # a block's disassembly, logged once when it is translated
                    if cur is None:
                        cur = int(m.group(1), 16)
                    cnt += 1
                    size[cur] = cnt
                    continue
                if not line.startswith('Trace'):
                    continue
                cur = None
                m = TRACE.search(line)
                if not m:
                    continue
                pc, fn = int(m.group(1), 16), m.group(2)
                if fn == entry and not intick:  # the tick starts
                    tick += 1
                    intick = True
                if intick and fn == 'main':  # back in the bench loop: the tick ended
                    intick = False
                    if tick + 1 >= a.count:
                        break
                if intick:
                    n = size.get(pc, 1)
                    if tick in hist:
                        hist[tick][fn] += n
                    mean[fn] += n
    finally:
        qemu.kill()
        qemu.wait()
        os.unlink(fifo)
        os.rmdir(tmp)
    if tick < 0:
        print('tick_profile: no call of %s seen (not a bench image?)' % entry, file=sys.stderr)
        return 2
    seen = tick + 1
    for k in want:
        h = hist[k]
        print('tick %d: %d instructions' % (k, sum(h.values())))
        for fn, n in h.most_common(a.top):
            print('  %7d  %s' % (n, fn))
    print('mean over %d ticks: %.0f instructions' % (seen, sum(mean.values()) / seen))
    for fn, n in mean.most_common(a.top):
        print('  %9.1f  %s' % (n / seen, fn))
    return 0


if __name__ == '__main__':
    sys.exit(main())
