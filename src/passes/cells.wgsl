// `#import cells`: the grid cell of a point (twin of `cell_coords` in src/passes/neighbours.rs).
#import params

// Cell coordinates of a point; (-1, -1) when outside the grid (NaN is outside).
fn cell_coords(p: Vector) -> vec2<i32> {
    let cx = floor((p.x - P.grid_origin_x) * P.inv_cell);
    let cy = floor((p.y - P.grid_origin_y) * P.inv_cell);
    if (cx >= 0.0 && cy >= 0.0 && cx < f32(P.grid_nx) && cy < f32(P.grid_ny)) {
        return vec2<i32>(i32(cx), i32(cy));
    }
    return vec2<i32>(-1, -1);
}
