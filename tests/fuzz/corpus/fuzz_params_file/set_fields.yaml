line: {scaling: log, canny_low: 40, canny_high: 120}
mask: {all_accepted_lines: false}
ransac: {max_iterations: 400}
cph: {min_count: 5}
