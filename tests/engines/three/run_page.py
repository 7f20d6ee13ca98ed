#!/usr/bin/env python3
"""Serves a folder on localhost, opens tests/engines/three/shots.html in headless Chromium
(WebGL2 through ANGLE: Mesa llvmpipe by default, or SwiftShader) once and writes the frames
the page puts into its DOM as PNG files. The page runs shots.js, or with --script another
module of this folder (character.js: a package on a skinned character).

  run_page.py --root DIR --three DIR --query 'pkg=/package/&obj=/hair.obj&view=highlight'
              --out DIR [--angle gl-egl|swiftshader] [--chromium chromium] [--importmap FILE]
              [--script shots.js]

URL paths: /harness/ = this folder, /three/ = the three.js package folder, /node_modules/ =
the folder that holds it (the other npm packages, MToon among them), everything else =
--root. With --importmap (a JSON import map) the page is shots.html with that map in place
of its own, and /node_modules/ is --root's own (an app that installed its packages there):
how an app imports packages installed into its node_modules. The page's time is bounded by
Chromium's --virtual-time-budget. Exit status 0
when the page says done and at least one frame came back; the page's error otherwise.
"""
import argparse
import base64
import functools
import html
import http.server
import os
import re
import subprocess
import sys
import threading

HERE = os.path.dirname(os.path.abspath(__file__))


class Handler(http.server.SimpleHTTPRequestHandler):
    def __init__(self, *args, root=None, three=None, page=None, app=False, **kwargs):
        self.glint_root = root
        self.glint_three = three
        self.glint_page = page
        self.glint_app = app
        super().__init__(*args, directory=root, **kwargs)

    def translate_path(self, path):
        path = path.split('?', 1)[0].split('#', 1)[0]
        if path == '/harness/shots.html' and self.glint_page:
            return self.glint_page
        prefixes = [('/harness/', HERE), ('/three/', self.glint_three)]
        if not self.glint_app:   # an app's page (--importmap) has its own node_modules under --root
            prefixes.append(('/node_modules/', os.path.dirname(self.glint_three)))
        for prefix, folder in prefixes:
            if path.startswith(prefix):
                rel = os.path.normpath(path[len(prefix):]).lstrip('/')
                if rel.startswith('..'):
                    return os.path.join(folder, 'missing')
                return os.path.join(folder, rel)
        return super().translate_path(path)

    def log_message(self, *args):
        pass


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--root', required=True)
    ap.add_argument('--three', required=True)
    ap.add_argument('--query', required=True)
    ap.add_argument('--out', required=True)
    ap.add_argument('--chromium', default='chromium')
    ap.add_argument('--budget-ms', default='60000')
    ap.add_argument('--angle', default='gl-egl', help='gl-egl (Mesa llvmpipe through EGL, default) or swiftshader')
    ap.add_argument('--importmap', help='a JSON import map to use instead of the page\'s own')
    ap.add_argument('--script', default='shots.js', help='the module of this folder the page runs (shots.js, character.js)')
    a = ap.parse_args()

    page = None
    if os.path.basename(a.script) != a.script or not os.path.isfile(os.path.join(HERE, a.script)):
        ap.error('--script: no module %r in %s' % (a.script, HERE))
    os.makedirs(a.out, exist_ok=True)
    if a.importmap or a.script != 'shots.js':
        with open(os.path.join(HERE, 'shots.html')) as f:
            text = f.read()
        if a.importmap:
            with open(a.importmap) as f:
                imports = f.read()
            text = re.sub(r'<script type="importmap">.*?</script>', lambda m: '<script type="importmap">\n' + imports + '\n</script>',
                          text, flags=re.S)
        text = text.replace('src="shots.js"', 'src="/harness/%s"' % a.script)
        page = os.path.join(os.path.abspath(a.out), 'shots.html')
        with open(page, 'w') as f:
            f.write(text)

    Handler.extensions_map = dict(Handler.extensions_map, **{'.js': 'text/javascript', '.mjs': 'text/javascript'})
    handler = functools.partial(Handler, root=os.path.abspath(a.root), three=os.path.abspath(a.three), page=page,
                                app=bool(a.importmap))
    server = http.server.ThreadingHTTPServer(('127.0.0.1', 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = 'http://127.0.0.1:%d/harness/shots.html?%s' % (server.server_address[1], a.query)
    profile = os.path.join(os.path.abspath(a.out), 'chromium-profile')
    os.makedirs(a.out, exist_ok=True)
    cmd = [a.chromium, '--headless', '--no-sandbox', '--disable-gpu-sandbox', '--use-angle=' + a.angle,
           '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--no-first-run', '--disable-extensions',
           '--user-data-dir=' + profile, '--virtual-time-budget=' + a.budget_ms, '--dump-dom', url]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    server.shutdown()
    dom = proc.stdout.decode('utf-8', 'replace')
    with open(os.path.join(a.out, 'dom.html'), 'w') as f:
        f.write(dom)
    with open(os.path.join(a.out, 'chromium.log'), 'wb') as f:
        f.write(proc.stderr)
    m = re.search(r'<pre id="glint-status">(.*?)</pre>', dom, re.S)
    state = html.unescape(m.group(1)) if m else 'no page (chromium exit %d)' % proc.returncode
    r = re.search(r'<pre id="glint-renderer">(.*?)</pre>', dom, re.S)
    if r:
        print('renderer:', html.unescape(r.group(1)))
        with open(os.path.join(a.out, 'renderer.txt'), 'w') as f:
            f.write(html.unescape(r.group(1)) + '\n')
    frames = re.findall(r'<pre id="glint-frame-([A-Za-z0-9_.-]+)">data:image/png;base64,([A-Za-z0-9+/=]+)</pre>', dom)
    notes = re.findall(r'<pre id="glint-note-([A-Za-z0-9_.-]+)">(.*?)</pre>', dom, re.S)
    for name, text in notes:
        with open(os.path.join(a.out, 'note.%s.txt' % name), 'w') as f:
            f.write(html.unescape(text) + '\n')
    for number, data in frames:
        with open(os.path.join(a.out, 'three.%s.png' % number), 'wb') as f:
            f.write(base64.b64decode(data))
    print('page:', state, '| frames:', len(frames))
    return 0 if state == 'done' and frames else 1


if __name__ == '__main__':
    sys.exit(main())
