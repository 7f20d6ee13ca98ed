#!/usr/bin/env python3
"""Frame time of a glint export --target three package's GlintHighlightMaterial (and, for a
--mode baked package, GlintBakedMaterial) against three.js's MeshBasicMaterial and
MeshToonMaterial and MToon (@pixiv/three-vrm-materials-mtoon, installed next to three.js)
on the same mesh and view, in headless Chromium (not a test: no timing is asserted
anywhere). Prints the milliseconds per frame (median of the rounds) and the ratios.

  perf.py --root DIR --three DIR --pkg /package/ --obj /hair_sample.obj [--angle gl-egl]
          [--size 640x480] [--frames 60] [--rounds 7] [--more baked=/baked_package/,...] [--indexed]

--more adds other packages (served from --root) to the same interleaved rounds under their
names: a baked package's GlintBakedMaterial, a direct one's GlintHighlightMaterial.
--indexed draws the mesh indexed (three.js's mergeVertices), as a glTF/VRM character's
meshes are, instead of OBJLoader's three vertices a triangle.

Real time, not virtual: Chromium runs until the page posts its result (at most --wait
seconds), then it is ended.
"""
import argparse
import functools
import http.server
import json
import os
import subprocess
import sys
import tempfile
import threading

sys.dont_write_bytecode = True   # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_page  # noqa: E402


class Handler(run_page.Handler):
    result = None
    done = threading.Event()

    def do_POST(self):
        n = int(self.headers.get('Content-Length', '0'))
        Handler.result = self.rfile.read(n).decode('utf-8', 'replace')
        self.send_response(200)
        self.end_headers()
        Handler.done.set()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--root', required=True)
    ap.add_argument('--three', required=True)
    ap.add_argument('--pkg', default='/package/')
    ap.add_argument('--obj', default='/hair_sample.obj')
    ap.add_argument('--angle', default='gl-egl')
    ap.add_argument('--size', default='640x480')
    ap.add_argument('--frames', default='60')
    ap.add_argument('--rounds', default='7')
    ap.add_argument('--more', default='')
    ap.add_argument('--indexed', action='store_true')
    ap.add_argument('--wait', type=float, default=300)
    ap.add_argument('--chromium', default='chromium')
    a = ap.parse_args()
    w, h = a.size.split('x')
    Handler.extensions_map = dict(Handler.extensions_map, **{'.js': 'text/javascript'})
    handler = functools.partial(Handler, root=os.path.abspath(a.root), three=os.path.abspath(a.three))
    server = http.server.ThreadingHTTPServer(('127.0.0.1', 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = 'http://127.0.0.1:%d/harness/perf.html?pkg=%s&obj=%s&w=%s&h=%s&frames=%s&rounds=%s&more=%s&indexed=%d' % (
        server.server_address[1], a.pkg, a.obj, w, h, a.frames, a.rounds, a.more, a.indexed)
    with tempfile.TemporaryDirectory(ignore_cleanup_errors=True) as profile:   # Chromium may still be writing
        cmd = [a.chromium, '--headless', '--no-sandbox', '--disable-gpu-sandbox', '--use-angle=' + a.angle,
               '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--no-first-run', '--disable-extensions',
               '--user-data-dir=' + profile, url]
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        finished = Handler.done.wait(a.wait)
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    server.shutdown()
    if not finished:
        print('no result from the page within %g s' % a.wait)
        return 1
    r = json.loads(Handler.result)
    if 'error' in r:
        print('page error:', r['error'])
        return 1
    ms = r['ms']
    print('renderer: %s, %dx%d, %d frames x %d rounds, %d vertices%s' % (r['renderer'], r['size'][0], r['size'][1], r['frames'],
                                                                       r['rounds'], r['vertices'], ' (indexed)' if a.indexed else ''))
    for k in ms:
        print('  %-6s %.3f ms/frame  (rounds: %s)' % (k, ms[k], ', '.join('%.2f' % t for t in r['all'][k])))
    for k in ms:
        if k not in ('basic', 'toon', 'mtoon'):
            print('  %s / mtoon = %.3f, %s / toon = %.3f, %s / basic = %.3f' %
                  (k, ms[k] / ms['mtoon'], k, ms[k] / ms['toon'], k, ms[k] / ms['basic']))
    # The same ratio round by round (a round's materials run seconds apart, so they share the
    # shared machine's load more closely than the medians of whole runs do): its median and range.
    for k in ms:
        if k not in ('basic', 'toon', 'mtoon'):
            per = sorted(t / m for t, m in zip(r['all'][k], r['all']['mtoon']))
            print('  %s / mtoon round by round: median %.3f (%.3f-%.3f)' % (k, per[len(per) // 2], per[0], per[-1]))
    return 0


if __name__ == '__main__':
    sys.exit(main())
