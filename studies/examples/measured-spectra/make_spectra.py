"""Writes the ILLUSTRATIVE spectrum tables of measured-spectra.json. They
are not measurements but the shapes a wave buoy records and a parametric
spectrum cannot represent: a swell and a wind sea together (bimodal), and
each alone. Each is a sum of JONSWAP spectra (Goda's form, each part
normalised numerically to its stated Hs), tabulated as a buoy's
processing writes them: frequency in Hz, density in m^2/Hz, every
0.005 Hz from 0.03 to 0.60 Hz. Plain Python: python3 make_spectra.py"""

import math


def jonswap_shape(f_hz, tp_s, gamma):
    fp = 1.0 / tp_s
    sigma = 0.07 if f_hz <= fp else 0.09
    r = math.exp(-((f_hz - fp) ** 2) / (2.0 * sigma**2 * fp**2))
    return f_hz**-5 * math.exp(-1.25 * (fp / f_hz) ** 4) * gamma**r


def jonswap_m2_hz(f_hz, hs_m, tp_s, gamma):
    # m0 of the shape by the trapezoid rule on a fine grid to 2 Hz.
    n, lo, hi = 200_000, 0.005, 2.0
    h = (hi - lo) / n
    m0 = h * sum(jonswap_shape(lo + i * h, tp_s, gamma) for i in range(1, n))
    m0 += 0.5 * h * (jonswap_shape(lo, tp_s, gamma) + jonswap_shape(hi, tp_s, gamma))
    return [jonswap_shape(f, tp_s, gamma) * hs_m**2 / 16.0 / m0 for f in f_hz]


F_HZ = [round(0.03 + 0.005 * i, 3) for i in range(115)]
SEAS = {
    "swell": [(1.5, 14.0, 5.0)],
    "wind-sea": [(1.5, 6.0, 3.3)],
    "swell-and-wind-sea": [(1.5, 14.0, 5.0), (1.5, 6.0, 3.3)],
}

for name, parts in SEAS.items():
    density = [sum(d) for d in zip(*(jonswap_m2_hz(F_HZ, *p) for p in parts))]
    with open(f"{name}.csv", "w") as out:
        out.write(f"# ILLUSTRATIVE {name}: a sum of JONSWAP spectra (Hs m, Tp s, gamma) {parts}\n")
        out.write("frequency_hz,density_m2_per_hz\n")
        for f, d in zip(F_HZ, density):
            out.write(f"{f:.3f},{d:.6e}\n")
