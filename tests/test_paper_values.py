"""The paper's values as the chapters quote them (liqdem.studies.paper_values), each to the paper's
precision and from liqdem.paper."""

from liqdem.paper import LIQUEFACTION_CYCLE, TABLE1
from liqdem.studies import paper_values as pv


def test_the_paper_s_values_keep_the_paper_s_precision():
    v = {k: repr(x) for k, x in pv.values().items()}
    assert v["paper_mu_all"] == "0.12 / 0.18 / 0.20" and v["paper_mu_UC3"] == "0.20"
    assert v["paper_mu_list"] == "0.12, 0.18 and 0.20" and v["paper_mu_final"] == "0.32"
    assert v["paper_e_all"] == "0.745 / 0.783 / 0.792" and v["paper_e_UC1"] == f"{TABLE1.void_ratio_uc1:.3f}"
    assert (v["paper_p_low"], v["paper_p0"], v["paper_q_amp"], v["paper_csr"]) == ("20", "100", "60", "0.3")
    assert v["paper_nl"] == f"{LIQUEFACTION_CYCLE}th" and v["paper_nl_n"] == str(LIQUEFACTION_CYCLE)
    assert v["paper_mu_r"] == "12" and v["paper_damping"] == "0.7"
    assert (v["paper_d_min"], v["paper_d50"], v["paper_d_max"], v["paper_d_mid"]) == ("0.150", "0.172", "0.212", "0.181")


def test_ordinals():
    assert [pv.ordinal(n) for n in (1, 2, 3, 4, 9, 11, 12, 13, 21, 22, 101)] == [
        "1st", "2nd", "3rd", "4th", "9th", "11th", "12th", "13th", "21st", "22nd", "101st"]
