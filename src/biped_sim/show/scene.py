"""A recording's static scene: the geoms MuJoCo's viewer shows, as meshes under their bodies."""

from __future__ import annotations

import mujoco
import numpy as np
import rerun as rr
import trimesh

FLOOR_HALF_M = (4.0, 0.6)  # [m] the drawn part of the floor plane at most, along and across
FLOOR_RGBA = (0.35, 0.35, 0.38, 1.0)
BLUE, ORANGE, GREY = (31, 119, 180), (255, 127, 14), (128, 128, 128)


def geom_mesh(model: mujoco.MjModel, geom: int) -> trimesh.Trimesh | None:
    """A triangle mesh of one geom in its own frame, or None for a type not drawn."""
    size = model.geom_size[geom]
    kind = model.geom_type[geom]
    g = mujoco.mjtGeom
    if kind == g.mjGEOM_BOX:
        return trimesh.creation.box(extents=2.0 * size)
    if kind == g.mjGEOM_SPHERE:
        return trimesh.creation.icosphere(subdivisions=2, radius=size[0])
    if kind == g.mjGEOM_ELLIPSOID:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
        mesh.apply_scale(size)
        return mesh
    if kind == g.mjGEOM_CAPSULE:
        return trimesh.creation.capsule(height=2.0 * size[1], radius=size[0])
    if kind == g.mjGEOM_CYLINDER:
        return trimesh.creation.cylinder(radius=size[0], height=2.0 * size[1])
    if kind == g.mjGEOM_PLANE:
        half = [
            min(size[0] or np.inf, FLOOR_HALF_M[0]),
            min(size[1] or np.inf, FLOOR_HALF_M[1]),
            0.001,
        ]
        return trimesh.creation.box(extents=2.0 * np.array(half))
    if kind == g.mjGEOM_MESH:
        mesh_id = model.geom_dataid[geom]
        v0, nv = model.mesh_vertadr[mesh_id], model.mesh_vertnum[mesh_id]
        f0, nf = model.mesh_faceadr[mesh_id], model.mesh_facenum[mesh_id]
        return trimesh.Trimesh(model.mesh_vert[v0 : v0 + nv], model.mesh_face[f0 : f0 + nf])
    return None


def log_geometry(rec: rr.RecordingStream, model: mujoco.MjModel) -> dict[int, str]:
    """Log the geoms MuJoCo's viewer shows by default (groups 0-2) as static meshes under
    their bodies; returns the moving bodies' entity paths by body id."""
    bodies: dict[int, str] = {}
    for geom in range(model.ngeom):
        mesh = geom_mesh(model, geom)
        if model.geom_group[geom] > 2 or mesh is None:
            continue
        body = int(model.geom_bodyid[geom])
        parent = f"world/robot/{model.body(body).name}" if body else "world"
        if body:
            bodies[body] = parent
        mat = model.geom_matid[geom]
        rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[geom]
        if not body:
            rgba = FLOOR_RGBA
        path = f"{parent}/{model.geom(geom).name or f'geom_{geom}'}"
        q = model.geom_quat[geom]
        rec.log(
            path,
            rr.Transform3D(
                translation=model.geom_pos[geom], quaternion=rr.Quaternion(xyzw=q[[1, 2, 3, 0]])
            ),
            rr.Mesh3D(
                vertex_positions=mesh.vertices,
                triangle_indices=mesh.faces,
                vertex_normals=mesh.vertex_normals,
                albedo_factor=(np.asarray(rgba) * 255).astype(np.uint8),
            ),
            static=True,
        )
    rec.log("world/cop", rr.Points3D.from_fields(radii=0.008, colors=[ORANGE]), static=True)
    rec.log("world/load_cells", rr.Arrows3D.from_fields(colors=[BLUE], radii=0.002), static=True)
    rec.log(
        "world/support_polygon",
        rr.LineStrips3D.from_fields(colors=[BLUE], radii=0.0015),
        static=True,
    )
    return bodies
