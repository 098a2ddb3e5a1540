"""Figures (matplotlib): simulation results (:mod:`.simulation`) and stability maps
(:mod:`.stability`). Functions take ``ax=`` where they draw one axes and return the figure
or artists; nothing here calls ``plt.show()``."""
