# One rule per scene: results/figures/<scene>.{png,pdf} from the netCDF results only.

for _scene in SCENES.values():

    rule:
        name:
            f"figure_{_scene.name}"
        input:
            gf_scenes.scene_inputs(config, _scene.name),
        output:
            png=report(
                gf_scenes.figure_path(_scene.name, "png"),
                caption=f"../report/{_scene.figure}.rst",
                category=_scene.category,
                labels={"scene": _scene.name, "figure": _scene.figure},
            ),
            pdf=gf_scenes.figure_path(_scene.name, "pdf"),
        params:
            scene=_scene.name,
            script=_scene.script_name,
            scene_config=config["scenes"][_scene.name],
            code=code_hash("plotting.py", "scenes.py"),
        log:
            f"results/logs/figures/{_scene.name}.log",
        localrule: True
        script:
            # formatted at run time: a loop variable here would resolve to the last scene
            "../scripts/{params.script}"
