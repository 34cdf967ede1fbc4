# One rule per scene: results/figures/<scene>.{png,pdf} from the netCDF results only, drawn by the
# scene's `draw:` function (granflow.plotting.figure.render_scene, also `python -m granflow figure`).

for _scene in SCENES.values():

    rule:
        name:
            f"figure_{_scene.name}"
        input:
            PLAN.scene_inputs(_scene.name),
        output:
            png=report(
                gf_paths.figure_path(_scene.name, "png"),
                caption=f"../report/{_scene.figure}.rst",
                category=_scene.category,
                labels={"scene": _scene.name, "figure": _scene.figure},
            ),
            pdf=gf_paths.figure_path(_scene.name, "pdf"),
        params:
            scene=_scene.name,
            scene_config=config["scenes"][_scene.name],
            code=CODE("figure.py", draw_module(_scene.draw)),
            grains=GRAINS_DATA,
        log:
            f"results/logs/figures/{_scene.name}.log",
        localrule: True
        conda: "../envs/granflow.yaml"
        script:
            "../scripts/figure.py"
