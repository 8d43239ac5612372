from glob import glob

from setuptools import find_packages, setup

package_name = "eaxle_bringup"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["py.typed", "scenarios/*.yaml", "layouts/*"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
        (f"lib/{package_name}", ["scripts/controller"]),
        (f"share/{package_name}/scenarios", glob("eaxle_bringup/scenarios/*.yaml")),
        (f"share/{package_name}/launch", glob("launch/*.launch.py")),
        (f"share/{package_name}/layouts", glob("eaxle_bringup/layouts/*")),
    ],
    python_requires=">=3.10",
    install_requires=[
        "eaxle_params",
        "eaxle_model",
        "eaxle_runtime",
        "eaxle_plant",
        "eaxle_supervisor",
        "eaxle_tv",
        "eaxle_can",
        "eaxle_analysis",
        "eaxle_sweep",
        "PyYAML>=6.0",
        "foxglove-sdk>=0.30",
    ],
    zip_safe=True,
    maintainer="eaxle maintainers",
    maintainer_email="maintainers@users.noreply.eaxle.example",
    description="Parameter files, graph runner and the eaxle CLI",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={"console_scripts": ["eaxle = eaxle_bringup.cli:main"]},
)
