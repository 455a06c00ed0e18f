"""Minimum-fuel flight within a given time (Grevtsov & Dymchenko §2-3) and fuel-priced delay.

- :mod:`model`: the energy-state point model on openap (GD eqs. 1-3).
- :mod:`wind`: wind along the route from any WindProvider (GD's ``V_g``).
- :mod:`programmes`: the climb, cruise and descent programmes (GD eqs. 8-10).
- :mod:`optimum`: lambda_t and the top of descent meeting range and time (eq. 4), the window.
- :mod:`suboptimal`: the sub-optimal control law of §3 flown on a point mass.
- :mod:`absorption`: the fuel of each way to absorb a delay and the cheapest mix.
"""
