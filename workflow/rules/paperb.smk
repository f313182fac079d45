# paperb stage rules: paper B (Hassan et al. 2016), campaign independent, cached per
# rotational speed R1-R4 (and per pad variant) under results/paperB/ (docs/greens-function.md).
# Helpers are constants and lambdas (rule files hold no function definitions; snakemake --lint).
# Each rule gets only the config subsections it uses, so that e.g. changing the number of
# random draws reruns the matching but not the simulations.
PB_SPEEDS = ["R1", "R2", "R3", "R4"]
PB_CFG = config["paperB"]
PB_VARIANTS = list(PB_CFG.get("pad", {}).get("variants", {}))
PB_DISC_FILES = {s: paths.PAPERB_DISC.format(rspeed=s) for s in PB_SPEEDS}
PB_PAD_FILES = {
    f"{v}__{s}": paths.PAPERB_PAD.format(variant=v, rspeed=s)
    for v in PB_VARIANTS
    for s in PB_SPEEDS
}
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
PB_TARGETS = (
    [paths.PAPERB_FIG.format(n=i) for i in range(1, 12)]
    + [paths.PAPERB_FIGURE.format(name="paperB_null_baseline.png")]
    + [
        paths.PAPERB_TABLE.format(name=f"paperB_{t}.{ext}")
        for t in [
            "table3",
            "table4",
            "table7",
            "table7_summary",
            "null_baseline",
            "audit",
            "greens_verification",
        ]
        + (
            [
                "table4_paper_procedure",
                "table7_paper_procedure",
                "paper_procedure_summary",
            ]
            if "forensics" in PB_CFG
            else []
        )
        for ext in ("csv", "md")
    ]
)


rule paperb_disc:
    input:
        ema=resource("paperB_table1.csv"),
        speeds=resource("paperB_table2.csv"),
        modes=resource("paperB_table3.csv"),
        pkg=PB_DISC_PKG,
    output:
        paths.PAPERB_DISC,
    log:
        "results/paperB/logs/paperb_disc/{rspeed}.log",
    wildcard_constraints:
        rspeed="R[1-4]",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg={"disc": PB_CFG.get("disc")},
    script:
        "../scripts/paperb_disc.py"


rule paperb_disc_tables:
    input:
        **PB_DISC_FILES,
        ema=resource("paperB_table1.csv"),
        modes=resource("paperB_table3.csv"),
        table4=resource("paperB_table4.csv"),
        pkg=PB_DISC_PKG,
    output:
        t3=report(
            paths.PAPERB_TABLE3,
            caption="../report/paperB_table3.rst",
            category="Paper B",
            subcategory="Disc (Tables 3-4, Figs 2-5)",
        ),
        t3md="results/paperB/tables/paperB_table3.md",
        t4=report(
            paths.PAPERB_TABLE4,
            caption="../report/paperB_table4.rst",
            category="Paper B",
            subcategory="Disc (Tables 3-4, Figs 2-5)",
        ),
        t4md="results/paperB/tables/paperB_table4.md",
    log:
        "results/paperB/logs/paperb_disc_tables/tables.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg={"disc": PB_CFG.get("disc")},
        speeds=PB_SPEEDS,
    script:
        "../scripts/paperb_disc_tables.py"


rule paperb_disc_figures:
    input:
        **PB_DISC_FILES,
        ema=resource("paperB_table1.csv"),
        t4=paths.PAPERB_TABLE4,
        pkg=PB_FIG_PKG,
    output:
        fig1=report(
            paths.PAPERB_FIG.format(n=1),
            caption="../report/paperB_fig1.rst",
            category="Paper B",
            subcategory="Disc (Tables 3-4, Figs 2-5)",
        ),
        fig2=report(
            paths.PAPERB_FIG.format(n=2),
            caption="../report/paperB_fig2.rst",
            category="Paper B",
            subcategory="Disc (Tables 3-4, Figs 2-5)",
        ),
        fig3=report(
            paths.PAPERB_FIG.format(n=3),
            caption="../report/paperB_fig3.rst",
            category="Paper B",
            subcategory="Disc (Tables 3-4, Figs 2-5)",
        ),
        fig4=report(
            paths.PAPERB_FIG.format(n=4),
            caption="../report/paperB_fig4.rst",
            category="Paper B",
            subcategory="Disc (Tables 3-4, Figs 2-5)",
        ),
        fig5=report(
            paths.PAPERB_FIG.format(n=5),
            caption="../report/paperB_fig5.rst",
            category="Paper B",
            subcategory="Disc (Tables 3-4, Figs 2-5)",
        ),
    log:
        "results/paperB/logs/paperb_disc_figures/figures.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    params:
        cfg={"disc": PB_CFG.get("disc")},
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
        paths.PAPERB_PAD,
    log:
        "results/paperB/logs/paperb_pad/{variant}_{rspeed}.log",
    wildcard_constraints:
        rspeed="R[1-4]",
        variant=r"[A-Za-z][A-Za-z0-9_]*",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        cfg={k: PB_CFG.get(k) for k in ("disc", "pad")},
    script:
        "../scripts/paperb_pad.py"


rule paperb_match:
    input:
        **PB_PAD_FILES,
        table7=resource("paperB_table7.csv"),
        pkg=PB_MATCH_PKG,
    output:
        t7=report(
            "results/paperB/tables/paperB_table7.csv",
            caption="../report/paperB_table7.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        t7md="results/paperB/tables/paperB_table7.md",
        summary=report(
            paths.PAPERB_TABLE7_SUMMARY,
            caption="../report/paperB_table7_summary.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        summary_md="results/paperB/tables/paperB_table7_summary.md",
        baseline=report(
            paths.PAPERB_NULL_BASELINE,
            caption="../report/paperB_null_baseline.rst",
            category="Paper B",
            subcategory="Honest error analysis",
        ),
        baseline_md="results/paperB/tables/paperB_null_baseline.md",
        dist=paths.PAPERB_RANDOM_BASELINE,
    log:
        "results/paperB/logs/paperb_match/match.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        cfg={"matching": PB_CFG.get("matching")},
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
        csv=report(
            paths.PAPERB_AUDIT,
            caption="../report/paperB_audit.rst",
            category="Paper B",
            subcategory="Honest error analysis",
        ),
        md="results/paperB/tables/paperB_audit.md",
    log:
        "results/paperB/logs/paperb_audit/audit.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        cfg={"pad": PB_CFG.get("pad")},
    script:
        "../scripts/paperb_audit.py"


rule paperb_forensics:
    input:
        table4=resource("paperB_table4.csv"),
        speeds=resource("paperB_table2.csv"),
        table7=resource("paperB_table7.csv"),
        pkg=pkg("paperb/tables.py", "paperb/forensics.py", "paperb/stage.py"),
    output:
        t4="results/paperB/tables/paperB_table4_paper_procedure.csv",
        t4md="results/paperB/tables/paperB_table4_paper_procedure.md",
        t7="results/paperB/tables/paperB_table7_paper_procedure.csv",
        t7md="results/paperB/tables/paperB_table7_paper_procedure.md",
        summary=report(
            paths.PAPERB_PROCEDURE_SUMMARY,
            caption="../report/paperB_paper_procedure.rst",
            category="Paper B",
            subcategory="Honest error analysis",
        ),
        summary_md="results/paperB/tables/paperB_paper_procedure_summary.md",
    log:
        "results/paperB/logs/paperb_forensics/forensics.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg={"forensics": PB_CFG.get("forensics")},
    script:
        "../scripts/paperb_forensics.py"


rule paperb_verify:
    input:
        pad=resource("paperB_table6.csv"),
        points=resource("paperB_table5.csv"),
        pkg=pkg("paperb/greens.py", "paperb/audit.py", "paperb/stage.py"),
    output:
        csv=report(
            "results/paperB/tables/paperB_greens_verification.csv",
            caption="../report/paperB_greens_verification.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        md="results/paperB/tables/paperB_greens_verification.md",
    log:
        "results/paperB/logs/paperb_verify/verify.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    params:
        cfg={k: PB_CFG.get(k) for k in ("pad", "verification")},
    script:
        "../scripts/paperb_verify.py"


rule paperb_pad_figures:
    input:
        **PB_PAD_FILES,
        pad=resource("paperB_table6.csv"),
        points=resource("paperB_table5.csv"),
        speeds=resource("paperB_table2.csv"),
        table7=resource("paperB_table7.csv"),
        match="results/paperB/tables/paperB_table7.csv",
        summary=paths.PAPERB_TABLE7_SUMMARY,
        dist=paths.PAPERB_RANDOM_BASELINE,
        pkg=PB_FIG_PKG,
    output:
        fig6=report(
            paths.PAPERB_FIG.format(n=6),
            caption="../report/paperB_fig6.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        fig7=report(
            paths.PAPERB_FIG.format(n=7),
            caption="../report/paperB_fig7.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        fig8=report(
            paths.PAPERB_FIG.format(n=8),
            caption="../report/paperB_fig8.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        fig9=report(
            paths.PAPERB_FIG.format(n=9),
            caption="../report/paperB_fig9.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        fig10=report(
            paths.PAPERB_FIG.format(n=10),
            caption="../report/paperB_fig10.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        fig11=report(
            paths.PAPERB_FIG.format(n=11),
            caption="../report/paperB_fig11.rst",
            category="Paper B",
            subcategory="Pad (Table 7, Figs 9-11)",
        ),
        null=report(
            "results/paperB/figures/paperB_null_baseline.png",
            caption="../report/paperB_null_baseline_fig.rst",
            category="Paper B",
            subcategory="Honest error analysis",
        ),
    log:
        "results/paperB/logs/paperb_pad_figures/figures.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    params:
        cfg={"pad": PB_CFG.get("pad")},
        variants=PB_VARIANTS,
        speeds=PB_SPEEDS,
    script:
        "../scripts/paperb_pad_figures.py"


rule paperb_all:
    input:
        PB_TARGETS,


# paper B outputs in rule all when config paperB.enabled is true
register_targets(lambda: PB_TARGETS if PB_CFG.get("enabled", False) else [])
