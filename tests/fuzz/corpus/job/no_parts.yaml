grasp_space: {depth: 5}
