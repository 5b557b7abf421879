import numpy as np, zlib, os
T = {'MET_FLOAT': np.float32, 'MET_SHORT': np.int16, 'MET_UCHAR': np.uint8, 'MET_USHORT': np.uint16,
     'MET_DOUBLE': np.float64, 'MET_INT': np.int32, 'MET_CHAR': np.int8, 'MET_UINT': np.uint32}
def read(path):
    raw = open(path, 'rb').read()
    hdr, pos = {}, 0
    while True:
        e = raw.index(b'\n', pos); line = raw[pos:e].decode(); pos = e + 1
        k, v = [s.strip() for s in line.split('=', 1)]; hdr[k] = v
        if k == 'ElementDataFile': break
    data = raw[pos:]
    if hdr.get('CompressedData', 'False') == 'True': data = zlib.decompress(data)
    dims = [int(x) for x in hdr['DimSize'].split()]
    nc = int(hdr.get('ElementNumberOfChannels', '1'))
    a = np.frombuffer(data, dtype=T[hdr['ElementType']])
    shape = dims[::-1] + ([nc] if nc > 1 else [])
    return a.reshape(shape).copy(), hdr
def write(path, arr, hdr):
    h = dict(hdr); h['CompressedData'] = 'False'; h.pop('CompressedDataSize', None)
    inv = {v: k for k, v in T.items()}; h['ElementType'] = inv[arr.dtype.type]
    keys = [k for k in h if k != 'ElementDataFile'] + ['ElementDataFile']
    with open(path, 'wb') as f:
        for k in keys: f.write(f"{k} = {h[k]}\n".encode())
        f.write(np.ascontiguousarray(arr).tobytes())
