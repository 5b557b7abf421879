# Prototype: a smooth (a, b) correction of the CBCT toward the warped CT, Gaussian-weighted moments.
import sys, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__file__)); import mha
from scipy.ndimage import gaussian_filter
cbct_p, warped_p, fov_p, out_p, sigma_mm, mode = sys.argv[1:7]
sigma_mm = float(sigma_mm)
S, h = mha.read(cbct_p); W, _ = mha.read(warped_p); F, _ = mha.read(fov_p)
S = S.astype(np.float64); W = W.astype(np.float64)
sp = [float(x) for x in h['ElementSpacing'].split()][::-1]
sig = [sigma_mm / s for s in sp]
valid = F > 0
d = W - S
med = np.median(d[valid])
lo, hi = (-250, 250) if mode == 'offsetsoft' else (-950, 1500)
w = (valid & (np.abs(d - med) < 300) & (W > lo) & (W < hi)).astype(np.float64)
G = lambda x: gaussian_filter(x, sig, mode='constant')
g = G(w) + 1e-9
ES, EW = G(w * S) / g, G(w * W) / g
if mode.startswith('offset'):
    a = np.ones_like(S); b = EW - ES
    if mode == 'offsetmean': b = b - b[valid].mean()
else:
    vS = np.maximum(G(w * S * S) / g - ES ** 2, 1.0); vW = np.maximum(G(w * W * W) / g - EW ** 2, 0.0)
    a = np.sqrt(vW / vS) if mode == 'std' else (G(w * S * W) / g - ES * EW) / vS
    a = np.clip(a, 0.5, 2.0); b = EW - a * ES
C = np.where(valid, a * S + b, S)
print('a in body: median %.3f p5 %.3f p95 %.3f; b median %.1f' % (np.median(a[w > 0]), np.percentile(a[w > 0], 5), np.percentile(a[w > 0], 95), np.median(b[w > 0])))
mha.write(out_p, C.astype(np.float32), h)
