#!/usr/bin/env python3
# Renders section dumps (tests/pipeline/test_badin.cpp Badin.DumpSections, VTRECON_DUMP_SECTIONS=DIR) as a PNG contact
# sheet: articulator cuts in colour, the lumen in grey, our region in black, its seals in magenta, the seed in red.
# Usage: R=40 python3 scripts/plot_section_dumps.py out.png DIR/plane_18.json DIR/plane_45.json ...  (numpy only)
import json, sys, zlib, struct, numpy as np
def png(path, img):
    h, w, _ = img.shape
    raw = b''.join(b'\x00' + img[y].tobytes() for y in range(h))
    def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    open(path, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
cols = [(31,119,180),(174,199,232),(255,127,14),(255,187,120),(44,160,44),(152,223,138),(214,39,40),(255,152,150),(148,103,189)]
files = sys.argv[2:]
W = 500
tiles = []
for f in files:
    j = json.load(open(f))
    img = np.full((W, W, 3), 255, np.uint8)
    c = np.array(j["seed"]); R = float(__import__("os").environ.get("R", "40"))
    def px(p): return ((p[0]-c[0]+R)/(2*R)*(W-1), (1-(p[1]-c[1]+R)/(2*R))*(W-1))
    def line(a, b, col, th=1):
        n = int(max(abs(px(a)[0]-px(b)[0]), abs(px(a)[1]-px(b)[1]))*2)+2
        for t in np.linspace(0, 1, n):
            x, y = px((a[0]+(b[0]-a[0])*t, a[1]+(b[1]-a[1])*t))
            xi, yi = int(x), int(y)
            for dx in range(-th+1, th):
                for dy in range(-th+1, th):
                    if 0 <= xi+dx < W and 0 <= yi+dy < W: img[yi+dy, xi+dx] = col
    for p in j.get('polys', []):
        for k in range(len(p)): line(p[k], p[(k+1) % len(p)], (0,0,0), 3)
    for ch in j.get('chains', []):
        p = ch['p']; col = cols[ch['a'] % len(cols)]
        for k in range(len(p)-1 + (1 if ch['closed'] else 0)): line(p[k], p[(k+1) % len(p)], col)
    for p in j.get('lumen_chains', []):
        for k in range(len(p)): line(p[k], p[(k+1) % len(p)], (120,120,120))
    lp = j.get('leak_path', [])
    for k in range(len(lp)-1): line(lp[k], lp[k+1], (0,200,220), 2)
    for s in j.get('seals', []): line(s[:2], s[2:], (230,0,200), 3)
    x, y = px(c); img[int(y)-3:int(y)+3, int(x)-3:int(x)+3] = (255,0,0)
    tiles.append(img)
while len(tiles) % 3: tiles.append(np.full((W, W, 3), 200, np.uint8))
rows = [np.concatenate(tiles[i:i+3], 1) for i in range(0, len(tiles), 3)]
png(sys.argv[1], np.concatenate(rows, 0))
