// `#import neighbours`: the cell of a point and the neighbour walk, written once (twin of
// src/core/shared/neighbours.rs). A pass that imports it declares `cell_start` (the cell-ordered
// particle range of every cell) and walks its neighbours j as
//
//     var walk = walk_from(xi);
//     while (walk_next(&walk)) { let j = walk.j; ... }
//
// visiting the block of cells `walk_reach` cells on each side of the point's (3×3 or 5×5; ×3 or
// ×5 planes in 3-D) plane by plane (z; one plane in 2-D) and row by row (bottom to top), each row
// one contiguous range.
#import cells

// The block around a cell in its plane, `walk_reach` cells on each side, as (x0, x1, y0, y1)
// clipped to the grid. A walk visits rows y0..=y1 of planes z0..=z1 and, within a row,
// particles cell_start[base + x0] .. cell_start[base + x1 + 1], base = (plane*ny + row)*nx.
fn block(c: vec3<i32>) -> vec4<u32> {
    let r = i32(P.walk_reach);
    let x0 = u32(max(c.x - r, 0));
    let x1 = u32(min(c.x + r, i32(P.grid_nx) - 1));
    let y0 = u32(max(c.y - r, 0));
    let y1 = u32(min(c.y + r, i32(P.grid_ny) - 1));
    return vec4<u32>(x0, x1, y0, y1);
}

struct Walk {
    // The current neighbour, valid after walk_next returned true.
    j: u32,
    // The next candidate and the end of the current row's range.
    next: u32,
    end: u32,
    row: u32,
    plane: u32,
    // The last plane of the block.
    z1: u32,
    // The block, as (x0, x1, y0, y1).
    b: vec4<u32>,
}

fn walk_row(w: ptr<function, Walk>) {
    let base = ((*w).plane * P.grid_ny + (*w).row) * P.grid_nx;
    (*w).next = cell_start[base + (*w).b.x];
    (*w).end = cell_start[base + (*w).b.y + 1u];
}

// The walk over the block around the cell of `x`.
fn walk_from(x: Vector) -> Walk {
    var w: Walk;
    let c = cell_coords(x);
    w.b = block(c);
    w.row = w.b.z;
    w.plane = u32(max(c.z - i32(P.walk_reach), 0));
    w.z1 = u32(min(c.z + i32(P.walk_reach), i32(P.grid_nz) - 1));
    w.j = 0u;
    walk_row(&w);
    return w;
}

// Moves to the next neighbour (into w.j); false when the block is done.
fn walk_next(w: ptr<function, Walk>) -> bool {
    while ((*w).next >= (*w).end) {
        if ((*w).row < (*w).b.w) {
            (*w).row += 1u;
        } else if ((*w).plane < (*w).z1) {
            (*w).plane += 1u;
            (*w).row = (*w).b.z;
        } else {
            return false;
        }
        walk_row(w);
    }
    (*w).j = (*w).next;
    (*w).next += 1u;
    return true;
}
