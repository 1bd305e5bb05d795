"""Camera tracking of filaments and tracers into the contract topics: arena circle and scale,
colour segmentation, splitting of touching tracers, the ordered midline (head first)."""
