"""Hypothesis strategies shared by the tests: random *valid* coefficient sets."""

from hypothesis import strategies as st

import coefficients


def coefficient_sets(neutral: bool = False) -> st.SearchStrategy[coefficients.CoefficientSet]:
    base = coefficients.load("hong2022")
    pos = st.floats(0.5, 50.0)
    neg = st.floats(-80.0, 0.0)

    @st.composite
    def build(draw):
        mass = draw(st.floats(2.0, 60.0))
        i_z = draw(st.floats(0.05, 5.0))
        weight = draw(st.floats(10.0, 600.0))
        buoyancy = weight if neutral else draw(st.floats(10.0, 600.0))
        return base.with_values(
            name="random", mass=mass, I_z=i_z, weight=weight, buoyancy=buoyancy,
            X_udot=-draw(pos), Y_vdot=-draw(pos), Z_wdot=-draw(pos), N_rdot=-draw(st.floats(0.0, 3.0)),
            X_u=draw(neg), Y_v=draw(neg), Z_w=draw(neg), N_r=draw(st.floats(-10.0, 0.0)),
            X_uu=draw(neg), Y_vv=draw(neg), Z_ww=draw(neg), N_rr=draw(st.floats(-20.0, 0.0)),
        )

    return build()
