# paperb stage rules: paper B (Hassan et al. 2016), campaign independent, cached per
# rotational speed R1-R4 (and per pad variant) under results/paperB/.
PB = "results/paperB"
PB_TABLES = PB + "/tables"
PB_FIGURES = PB + "/figures"
PB_SPEEDS = ["R1", "R2", "R3", "R4"]
PB_CFG = config["paperB"]
PB_VARIANTS = list(PB_CFG.get("pad", {}).get("variants", {}))
PB_DISC = PB + "/disc/{rspeed}.nc"
PB_PAD = PB + "/pad/{variant}/{rspeed}.nc"
PB_CAT = "Paper B"
PB_DISC_PKG = pkg("paperb/tables.py", "paperb/disc.py", "paperb/stage.py")
PB_PAD_PKG = pkg(
    "paperb/tables.py",
    "paperb/disc.py",
    "paperb/greens.py",
    "paperb/pad.py",
    "paperb/audit.py",
    "paperb/stage.py",
)
PB_MATCH_PKG = pkg("paperb/tables.py", "paperb/matching.py", "paperb/stage.py")
PB_FIG_PKG = pkg("figures/paperb.py", "figures/style.py")


def pb_disc_files(wildcards=None):
    return {s: PB_DISC.format(rspeed=s) for s in PB_SPEEDS}


def pb_pad_files(wildcards=None):
    return {
        f"{v}__{s}": PB_PAD.format(variant=v, rspeed=s)
        for v in PB_VARIANTS
        for s in PB_SPEEDS
    }


def pb_report(path, name, sub):
    return report(
        path,
        caption=f"../report/paperB_{name}.rst",
        category=PB_CAT,
        subcategory=sub,
    )


rule paperb_disc:
    input:
        ema=resource("paperB_table1.csv"),
        speeds=resource("paperB_table2.csv"),
        modes=resource("paperB_table3.csv"),
        pkg=PB_DISC_PKG,
    output:
        PB_DISC,
    log:
        PB + "/logs/paperb_disc/{rspeed}.log",
    wildcard_constraints:
        rspeed="R[1-4]",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=PB_CFG,
    script:
        "../scripts/paperb_disc.py"


rule paperb_disc_tables:
    input:
        unpack(pb_disc_files),
        ema=resource("paperB_table1.csv"),
        modes=resource("paperB_table3.csv"),
        table4=resource("paperB_table4.csv"),
        pkg=PB_DISC_PKG,
    output:
        t3=pb_report(
            PB_TABLES + "/paperB_table3.csv", "table3", "Disc (Tables 3-4, Figs 2-5)"
        ),
        t3md=PB_TABLES + "/paperB_table3.md",
        t4=pb_report(
            PB_TABLES + "/paperB_table4.csv", "table4", "Disc (Tables 3-4, Figs 2-5)"
        ),
        t4md=PB_TABLES + "/paperB_table4.md",
    log:
        PB + "/logs/paperb_disc_tables/tables.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=PB_CFG,
        speeds=PB_SPEEDS,
    script:
        "../scripts/paperb_disc_tables.py"


rule paperb_disc_figures:
    input:
        unpack(pb_disc_files),
        ema=resource("paperB_table1.csv"),
        t4=PB_TABLES + "/paperB_table4.csv",
        pkg=PB_FIG_PKG,
    output:
        fig1=pb_report(
            PB_FIGURES + "/paperB_fig1.png", "fig1", "Disc (Tables 3-4, Figs 2-5)"
        ),
        fig2=pb_report(
            PB_FIGURES + "/paperB_fig2.png", "fig2", "Disc (Tables 3-4, Figs 2-5)"
        ),
        fig3=pb_report(
            PB_FIGURES + "/paperB_fig3.png", "fig3", "Disc (Tables 3-4, Figs 2-5)"
        ),
        fig4=pb_report(
            PB_FIGURES + "/paperB_fig4.png", "fig4", "Disc (Tables 3-4, Figs 2-5)"
        ),
        fig5=pb_report(
            PB_FIGURES + "/paperB_fig5.png", "fig5", "Disc (Tables 3-4, Figs 2-5)"
        ),
    log:
        PB + "/logs/paperb_disc_figures/figures.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    params:
        cfg=PB_CFG,
        speeds=PB_SPEEDS,
    script:
        "../scripts/paperb_disc_figures.py"


rule paperb_pad:
    input:
        ema=resource("paperB_table1.csv"),
        speeds=resource("paperB_table2.csv"),
        modes=resource("paperB_table3.csv"),
        points=resource("paperB_table5.csv"),
        pad=resource("paperB_table6.csv"),
        pkg=PB_PAD_PKG,
    output:
        PB_PAD,
    log:
        PB + "/logs/paperb_pad/{variant}_{rspeed}.log",
    wildcard_constraints:
        rspeed="R[1-4]",
        variant=r"[A-Za-z][A-Za-z0-9_]*",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        cfg=PB_CFG,
    script:
        "../scripts/paperb_pad.py"


rule paperb_match:
    input:
        unpack(pb_pad_files),
        table7=resource("paperB_table7.csv"),
        pkg=PB_MATCH_PKG,
    output:
        t7=pb_report(
            PB_TABLES + "/paperB_table7.csv", "table7", "Pad (Table 7, Figs 9-11)"
        ),
        t7md=PB_TABLES + "/paperB_table7.md",
        summary=pb_report(
            PB_TABLES + "/paperB_table7_summary.csv",
            "table7_summary",
            "Pad (Table 7, Figs 9-11)",
        ),
        summary_md=PB_TABLES + "/paperB_table7_summary.md",
        baseline=pb_report(
            PB_TABLES + "/paperB_null_baseline.csv",
            "null_baseline",
            "Honest error analysis",
        ),
        baseline_md=PB_TABLES + "/paperB_null_baseline.md",
        dist=PB + "/matching/random_baseline.nc",
    log:
        PB + "/logs/paperb_match/match.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        cfg=PB_CFG,
        variants=PB_VARIANTS,
    script:
        "../scripts/paperb_match.py"


rule paperb_audit:
    input:
        pad=resource("paperB_table6.csv"),
        points=resource("paperB_table5.csv"),
        table7=resource("paperB_table7.csv"),
        pkg=pkg("paperb/audit.py", "paperb/greens.py", "paperb/stage.py"),
    output:
        csv=pb_report(PB_TABLES + "/paperB_audit.csv", "audit", "Honest error analysis"),
        md=PB_TABLES + "/paperB_audit.md",
    log:
        PB + "/logs/paperb_audit/audit.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        cfg=PB_CFG,
    script:
        "../scripts/paperb_audit.py"


rule paperb_verify:
    input:
        pad=resource("paperB_table6.csv"),
        points=resource("paperB_table5.csv"),
        pkg=pkg("paperb/greens.py", "paperb/audit.py", "paperb/stage.py"),
    output:
        csv=pb_report(
            PB_TABLES + "/paperB_greens_verification.csv",
            "greens_verification",
            "Pad (Table 7, Figs 9-11)",
        ),
        md=PB_TABLES + "/paperB_greens_verification.md",
    log:
        PB + "/logs/paperb_verify/verify.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    params:
        cfg=PB_CFG,
    script:
        "../scripts/paperb_verify.py"


rule paperb_pad_figures:
    input:
        unpack(pb_pad_files),
        pad=resource("paperB_table6.csv"),
        points=resource("paperB_table5.csv"),
        speeds=resource("paperB_table2.csv"),
        table7=resource("paperB_table7.csv"),
        match=PB_TABLES + "/paperB_table7.csv",
        summary=PB_TABLES + "/paperB_table7_summary.csv",
        dist=PB + "/matching/random_baseline.nc",
        pkg=PB_FIG_PKG,
    output:
        fig6=pb_report(
            PB_FIGURES + "/paperB_fig6.png", "fig6", "Pad (Table 7, Figs 9-11)"
        ),
        fig7=pb_report(
            PB_FIGURES + "/paperB_fig7.png", "fig7", "Pad (Table 7, Figs 9-11)"
        ),
        fig8=pb_report(
            PB_FIGURES + "/paperB_fig8.png", "fig8", "Pad (Table 7, Figs 9-11)"
        ),
        fig9=pb_report(
            PB_FIGURES + "/paperB_fig9.png", "fig9", "Pad (Table 7, Figs 9-11)"
        ),
        fig10=pb_report(
            PB_FIGURES + "/paperB_fig10.png", "fig10", "Pad (Table 7, Figs 9-11)"
        ),
        fig11=pb_report(
            PB_FIGURES + "/paperB_fig11.png", "fig11", "Pad (Table 7, Figs 9-11)"
        ),
        null=pb_report(
            PB_FIGURES + "/paperB_null_baseline.png",
            "null_baseline_fig",
            "Honest error analysis",
        ),
    log:
        PB + "/logs/paperb_pad_figures/figures.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    params:
        cfg=PB_CFG,
        variants=PB_VARIANTS,
        speeds=PB_SPEEDS,
    script:
        "../scripts/paperb_pad_figures.py"


def pb_targets():
    figs = [f"fig{i}" for i in range(1, 12)] + ["null_baseline"]
    tabs = ["table3", "table4", "table7", "table7_summary", "null_baseline", "audit"]
    tabs.append("greens_verification")
    out = [f"{PB_FIGURES}/paperB_{f}.png" for f in figs]
    out += [f"{PB_TABLES}/paperB_{t}.{ext}" for t in tabs for ext in ("csv", "md")]
    return out


rule paperb_all:
    input:
        pb_targets(),


@register_targets
def _paperb_targets():
    """Paper B outputs when config paperB.enabled is true."""
    return pb_targets() if PB_CFG.get("enabled", False) else []
